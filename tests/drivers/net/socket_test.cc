// A connected UDP socket takes datagrams from its peer's address alone, on
// loopback with two addresses (127.0.0.1 and 127.0.0.2 both answer on
// Linux); accepted sockets send at once; reads carry the kernel's stamp.

#include "drivers/net/socket.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <string>
#include <utility>

#include "absl/time/clock.h"
#include "gtest/gtest.h"
#include "tests/testing/kernel_stamps.h"

namespace legd::net {
namespace {

void SendFrom(const std::string& from_host, uint16_t to_port, const std::string& payload) {
  auto fd = BindUdp(from_host, 0);
  ASSERT_TRUE(fd.ok()) << fd.status();
  auto to = ResolveIpv4("127.0.0.1", to_port);
  ASSERT_TRUE(to.ok());
  ASSERT_EQ(sendto(fd->get(), payload.data(), payload.size(), 0,
                   reinterpret_cast<const sockaddr*>(&*to), sizeof(*to)),
            static_cast<ssize_t>(payload.size()));
}

// The next datagram within 200 ms and its sender's address, or "".
std::pair<std::string, std::string> Receive(int fd) {
  if (!WaitReadable(fd, absl::Milliseconds(200)).value_or(false)) return {"", ""};
  char buf[64];
  sockaddr_in from{};
  socklen_t len = sizeof(from);
  const ssize_t n = recvfrom(fd, buf, sizeof(buf), 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) return {"", ""};
  char addr[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &from.sin_addr, addr, sizeof(addr));
  return {std::string(buf, static_cast<size_t>(n)), addr};
}

TEST(ConnectUdpTest, OnlyThePeersAddressGetsThroughFromAnyPort) {
  auto fd = BindUdp("127.0.0.1", 0);
  ASSERT_TRUE(fd.ok()) << fd.status();
  const uint16_t port = *LocalPort(fd->get());
  auto peer = ConnectUdp(fd->get(), "127.0.0.1");
  ASSERT_TRUE(peer.ok()) << peer.status();
  EXPECT_EQ(FormatIpv4(*peer), "127.0.0.1:0");
  SendFrom("127.0.0.2", port, "spoofed");
  SendFrom("127.0.0.1", port, "one");
  SendFrom("127.0.0.1", port, "two");  // from another source port
  EXPECT_EQ(Receive(fd->get()), std::make_pair(std::string("one"), std::string("127.0.0.1")));
  EXPECT_EQ(Receive(fd->get()), std::make_pair(std::string("two"), std::string("127.0.0.1")));
  EXPECT_EQ(Receive(fd->get()).first, "") << "the kernel dropped 127.0.0.2's datagram";
}

// Why a reader still compares each sender: what was queued before the
// connect stays queued.
TEST(ConnectUdpTest, DatagramsQueuedBeforeTheConnectStillArrive) {
  auto fd = BindUdp("127.0.0.1", 0);
  ASSERT_TRUE(fd.ok()) << fd.status();
  SendFrom("127.0.0.2", *LocalPort(fd->get()), "early");
  ASSERT_TRUE(WaitReadable(fd->get(), absl::Milliseconds(200)).value_or(false));
  ASSERT_TRUE(ConnectUdp(fd->get(), "127.0.0.1").ok());
  EXPECT_EQ(Receive(fd->get()), std::make_pair(std::string("early"), std::string("127.0.0.2")));
}

// The emulators' accepted sockets send each packet at once: Nagle held a
// scan's last segment for the receiver's delayed ACK (scans 25-50 ms late).
TEST(NoDelayTest, AnAcceptedSocketSendsSmallWritesAtOnce) {
  auto listen = ListenTcp("127.0.0.1", 0);
  ASSERT_TRUE(listen.ok()) << listen.status();
  auto port = LocalPort(listen->get());
  ASSERT_TRUE(port.ok());
  auto client = ConnectTcp("127.0.0.1", *port, absl::Seconds(1));
  ASSERT_TRUE(client.ok()) << client.status();
  ASSERT_TRUE(WaitReadable(listen->get(), absl::Seconds(1)).value_or(false));
  UniqueFd accepted(accept(listen->get(), nullptr, nullptr));
  ASSERT_TRUE(accepted.valid());
  const auto option = [](int fd, int name) {
    int v = 0;
    socklen_t len = sizeof(v);
    EXPECT_EQ(getsockopt(fd, IPPROTO_TCP, name, &v, &len), 0);
    return v;
  };
  EXPECT_EQ(option(accepted.get(), TCP_NODELAY), 0) << "Linux's default: Nagle on";
  NoDelay(accepted.get());
  EXPECT_NE(option(accepted.get(), TCP_NODELAY), 0);
  QuickAck(client->get());
  EXPECT_NE(option(client->get(), TCP_QUICKACK), 0);
}

// A connected TCP pair on loopback: the client end, and the end accepted.
std::pair<UniqueFd, UniqueFd> TcpPair() {
  auto listen = ListenTcp("127.0.0.1", 0);
  EXPECT_TRUE(listen.ok()) << listen.status();
  auto client = ConnectTcp("127.0.0.1", *LocalPort(listen->get()), absl::Seconds(1));
  EXPECT_TRUE(client.ok()) << client.status();
  EXPECT_TRUE(WaitReadable(listen->get(), absl::Seconds(1)).value_or(false));
  return {std::move(*client), UniqueFd(accept(listen->get(), nullptr, nullptr))};
}

// CLOCK_REALTIME as the kernel reads it (absl::Now() extrapolates).
absl::Time KernelNow() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return absl::TimeFromTimespec(ts);
}

// The kernel's stamp says when bytes reached the host, however late the
// reader takes them (here 20 ms).
TEST(ReceiveStampedTest, TcpBytesCarryWhenTheyCameNotWhenTheyWereRead) {
  auto [client, server] = TcpPair();
  if (!StampReceives(client.get())) GTEST_SKIP() << "this kernel does not stamp receives";
  ASSERT_TRUE(testing::AwaitKernelStamps(client.get(), server.get()));
  const absl::Time before = KernelNow();
  ASSERT_EQ(write(server.get(), "scan", 4), 4);
  ASSERT_TRUE(WaitReadable(client.get(), absl::Seconds(1)).value_or(false));
  const absl::Time came = KernelNow();
  absl::SleepFor(absl::Milliseconds(20));
  char buf[16];
  const Received r = ReceiveStamped(client.get(), buf, sizeof(buf));
  const absl::Time read = KernelNow();
  ASSERT_EQ(r.bytes, 4);
  ASSERT_TRUE(r.kernel_stamp.has_value()) << "no SO_TIMESTAMPNS stamp on a TCP read";
  EXPECT_GE(*r.kernel_stamp, before);
  EXPECT_LE(*r.kernel_stamp, came) << "stamped after the socket was readable";
  EXPECT_GE(read - *r.kernel_stamp, absl::Milliseconds(20));
}

// UDP reads give the sender as recvfrom did. (A UDP read always carries a
// stamp: the kernel stamps an unstamped datagram as it is read.)
TEST(ReceiveStampedTest, UdpGivesTheSender) {
  auto fd = BindUdp("127.0.0.1", 0);
  ASSERT_TRUE(fd.ok()) << fd.status();
  StampReceives(fd->get());
  SendFrom("127.0.0.2", *LocalPort(fd->get()), "datagram");
  ASSERT_TRUE(WaitReadable(fd->get(), absl::Seconds(1)).value_or(false));
  char buf[16];
  sockaddr_in from{};
  const Received r = ReceiveStamped(fd->get(), buf, sizeof(buf), &from);
  ASSERT_EQ(r.bytes, 8);
  EXPECT_TRUE(r.kernel_stamp.has_value());
  char addr[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &from.sin_addr, addr, sizeof(addr));
  EXPECT_STREQ(addr, "127.0.0.2");
}

TEST(ReceiveStampedTest, ASocketNotAskedForStampsHasNone) {
  auto [client, server] = TcpPair();
  ASSERT_EQ(write(server.get(), "scan", 4), 4);
  ASSERT_TRUE(WaitReadable(client.get(), absl::Seconds(1)).value_or(false));
  char buf[16];
  const Received r = ReceiveStamped(client.get(), buf, sizeof(buf));
  EXPECT_EQ(r.bytes, 4);
  EXPECT_FALSE(r.kernel_stamp.has_value());
}

}  // namespace
}  // namespace legd::net
