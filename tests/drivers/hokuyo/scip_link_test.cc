// ScipLink's waits: a reply that came before the deadline is taken even
// when the waiting thread runs late; none is a DEADLINE_EXCEEDED.

#include "drivers/hokuyo/scip_link.h"

#include <sys/socket.h>
#include <unistd.h>

#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

struct LinkPair {
  LinkPair() {
    int fds[2];
    EXPECT_EQ(socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds), 0);
    link.emplace(net::UniqueFd(fds[0]), &clock, [] { return false; });
    peer = net::UniqueFd(fds[1]);
  }
  void PeerSends(const std::string& bytes) {
    ASSERT_EQ(write(peer.get(), bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  RealClock clock;
  std::optional<ScipLink> link;
  net::UniqueFd peer;
};

// A zero timeout is the extreme late reader: the deadline has passed at the
// call, and the reply is already in the socket (a socketpair delivers on write).
TEST(ScipLinkTest, AReplyThatCameInTimeIsTakenByALateReader) {
  LinkPair p;
  p.PeerSends(EncodeScipReply({"VV", "00", {"VEND:Hokuyo;"}}));
  auto reply = p.link->Await("VV", absl::ZeroDuration());
  ASSERT_TRUE(reply.ok()) << reply.status();
  EXPECT_EQ(reply->echo, "VV");
}

TEST(ScipLinkTest, NoReplyIsADeadlineAndOtherRepliesAreSkipped) {
  LinkPair p;
  p.PeerSends(EncodeScipReply({"PP", "00", {}}));
  auto reply = p.link->Await("VV", absl::Milliseconds(20));
  EXPECT_EQ(reply.status().code(), absl::StatusCode::kDeadlineExceeded) << reply.status();
  EXPECT_EQ(p.link->stale_replies(), 1u);
}

}  // namespace
}  // namespace legd::hokuyo
