// ScipLink's waits: a reply that came before the deadline is taken even
// when the waiting thread runs late; none is a DEADLINE_EXCEEDED. Its reads
// are dated no later than their bytes arrived.

#include "drivers/hokuyo/scip_link.h"

#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/arrive_while_blocked.h"

namespace legd::hokuyo {
namespace {

struct LinkPair {
  explicit LinkPair(const Clock* clock = &real) {
    int fds[2];
    EXPECT_EQ(socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds), 0);
    link.emplace(net::UniqueFd(fds[0]), clock, [] { return false; });
    peer = net::UniqueFd(fds[1]);
  }
  void PeerSends(const std::string& bytes) {
    ASSERT_EQ(write(peer.get(), bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  static inline RealClock real;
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

// A scan of more than one read's worth that wakes an idle reader: every
// read of it is dated from the wake, not from before the wait (which would
// age it by the wait, and its setpoint go stale early).
TEST(ScipLinkTest, ABurstThatEndsAnIdleWaitIsDatedFromTheWakeOverAllItsReads) {
  testing::FakeClock clock;
  LinkPair p(&clock);
  const MonoTime wake = clock.Monotonic() + absl::Milliseconds(40);
  constexpr size_t kBurst = 20'000;  // two reads of up to 16 kB
  std::string bytes;
  std::vector<MonoTime> arrivals;
  {
    testing::ArriveWhileBlocked arrive([&] {  // 40 ms into the link's wait
      clock.Advance(absl::Milliseconds(40));
      p.PeerSends(std::string(kBurst, 'x'));
    });
    auto read = p.link->ReadSome(absl::Seconds(5), &bytes);
    ASSERT_TRUE(read.ok() && *read) << read.status();
    ASSERT_TRUE(arrive.Arrived()) << "the link never waited";
    arrivals.push_back((*read)->arrival);
  }
  while (bytes.size() < kBurst) {
    clock.Advance(absl::Milliseconds(3));  // decoding, the callback
    auto read = p.link->ReadSome(absl::Seconds(5), &bytes);
    ASSERT_TRUE(read.ok() && *read) << read.status();
    arrivals.push_back((*read)->arrival);
  }
  ASSERT_GE(arrivals.size(), 2u) << "one read took it all";
  for (const MonoTime& a : arrivals) EXPECT_EQ(a, wake);
}

}  // namespace
}  // namespace legd::hokuyo
