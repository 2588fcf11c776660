// ReadDating over a real socket pair on a fake clock. Bytes that come
// while the reader waits are sent by ArriveWhileBlocked once the reader is
// asleep in poll, so each case takes the same path every run. Then the
// kernel's stamps, on the host's clock over TCP.

#include "drivers/net/read_dating.h"

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <string>

#include "absl/time/clock.h"
#include "drivers/net/socket.h"
#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/arrive_while_blocked.h"
#include "tests/testing/kernel_stamps.h"

namespace legd::net {
namespace {

class ReadDatingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    int fds[2];
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
    reader_ = UniqueFd(fds[0]);
    writer_ = UniqueFd(fds[1]);
    start_ = clock_.Monotonic();
  }
  MonoTime At(int ms) const { return start_ + absl::Milliseconds(ms); }
  void SetTime(int ms) { clock_.Advance(At(ms) - clock_.Monotonic()); }
  void Send(size_t bytes) {
    const std::string data(bytes, 'x');
    ASSERT_EQ(write(writer_.get(), data.data(), bytes), static_cast<ssize_t>(bytes));
  }
  // AwaitReadable (which must say readable), one read of at most `max`
  // bytes returning at `returned_ms`: the read's date.
  MonoTime ReadOnce(ReadDating& dating, size_t max, int returned_ms) {
    auto readable = dating.AwaitReadable(reader_.get(), absl::Seconds(5));
    EXPECT_TRUE(readable.ok() && *readable);
    char buf[256];
    EXPECT_GT(read(reader_.get(), buf, std::min(max, sizeof(buf))), 0);
    SetTime(returned_ms);
    return dating.Dated(reader_.get(), At(returned_ms));
  }
  // Reads once after an idle wait that `bytes` end at `wake_ms`.
  MonoTime ReadAfterIdleWait(ReadDating& dating, size_t bytes, int wake_ms, size_t max,
                             int returned_ms) {
    testing::ArriveWhileBlocked arrive([&] {
      SetTime(wake_ms);
      Send(bytes);
    });
    const MonoTime date = ReadOnce(dating, max, returned_ms);
    EXPECT_TRUE(arrive.Arrived()) << "the reader never waited";
    return date;
  }

  testing::FakeClock clock_;
  MonoTime start_;
  UniqueFd reader_, writer_;
};

TEST_F(ReadDatingTest, ABurstThatEndsAnIdleWaitIsDatedFromTheWakeOverAllItsReads) {
  ReadDating dating(clock_, At(0));
  SetTime(100);  // the reader looks at 100 ms and waits; 300 bytes wake it at 140
  EXPECT_EQ(ReadAfterIdleWait(dating, 300, 140, 100, 141), At(140));
  // The reads that take the rest of the burst: its bytes came at the wake,
  // not at 100 ms when the wait began.
  EXPECT_EQ(ReadOnce(dating, 100, 150), At(140));
  EXPECT_EQ(ReadOnce(dating, 100, 160), At(140));
}

TEST_F(ReadDatingTest, BytesThatWaitedWhileTheReaderWasBusyAreDatedWhenTheSocketWasLastSeenEmpty) {
  ReadDating dating(clock_, At(0));
  SetTime(5);
  // Woken at 10 ms, the read returns at 20 and leaves the socket empty.
  EXPECT_EQ(ReadAfterIdleWait(dating, 50, 10, 100, 20), At(10));
  // The reader runs the pipeline until 60 ms; the next scan came meanwhile,
  // after the socket was seen empty at 20.
  Send(50);
  EXPECT_EQ(ReadOnce(dating, 100, 60), At(20));
}

TEST_F(ReadDatingTest, BytesWaitingBeforeTheFirstLookAreDatedFromTheRequest) {
  Send(50);
  ReadDating dating(clock_, At(5));  // requested at 5 ms
  EXPECT_EQ(ReadOnce(dating, 100, 30), At(5));
}

TEST_F(ReadDatingTest, WithNothingKnownEmptyAReadIsDatedByItsReturn) {
  Send(50);
  ReadDating dating(clock_);
  EXPECT_EQ(ReadOnce(dating, 100, 30), At(30));
}

// A read is dated by its own bounds only: never raised to the date of the
// read before it, which may be late (a wake's latency) where this one is not.
TEST_F(ReadDatingTest, ADateIsNeverRaisedToTheOneBefore) {
  ReadDating dating(clock_);
  Send(50);
  EXPECT_EQ(ReadOnce(dating, 100, 30), At(30));
  Send(50);
  auto readable = dating.AwaitReadable(reader_.get(), absl::Seconds(1));
  ASSERT_TRUE(readable.ok() && *readable);
  char buf[64];
  ASSERT_GT(read(reader_.get(), buf, sizeof(buf)), 0);
  EXPECT_EQ(dating.Dated(reader_.get(), At(20)), At(20)) << "a bound before the last date";
}

TEST_F(ReadDatingTest, AnIdleLookDatesTheEmptySocketFromBeforeItLooked) {
  ReadDating dating(clock_);
  SetTime(7);
  auto readable = dating.AwaitReadable(reader_.get(), absl::ZeroDuration());
  ASSERT_TRUE(readable.ok());
  EXPECT_FALSE(*readable);
  Send(50);  // after the look: dated from it, never later
  EXPECT_EQ(ReadOnce(dating, 100, 30), At(7));
}

// On the host's clock, over TCP with kernel stamps: bytes the reader takes
// 30 ms late, with nothing known of when the socket was empty, are dated
// within 5 ms of when they were sent.
TEST(ReadDatingKernelTest, BytesReadLateAreDatedByTheKernelsStamp) {
  auto listen = ListenTcp("127.0.0.1", 0);
  ASSERT_TRUE(listen.ok()) << listen.status();
  auto client = ConnectTcp("127.0.0.1", *LocalPort(listen->get()), absl::Seconds(1));
  ASSERT_TRUE(client.ok()) << client.status();
  ASSERT_TRUE(WaitReadable(listen->get(), absl::Seconds(1)).value_or(false));
  UniqueFd server(accept(listen->get(), nullptr, nullptr));
  if (!StampReceives(client->get())) GTEST_SKIP() << "this kernel does not stamp receives";
  ASSERT_TRUE(testing::AwaitKernelStamps(client->get(), server.get()));
  RealClock clock;
  ReadDating dating(clock);
  const MonoTime before = RealClock::SteadyNow();
  ASSERT_EQ(write(server.get(), "scan", 4), 4);
  const MonoTime sent = RealClock::SteadyNow();
  ASSERT_TRUE(WaitReadable(client->get(), absl::Seconds(1)).value_or(false));
  absl::SleepFor(absl::Milliseconds(30));  // the reader runs the last scan's pipeline
  auto readable = dating.AwaitReadable(client->get(), absl::Seconds(1));
  ASSERT_TRUE(readable.ok() && *readable);
  char buf[16];
  const Received r = ReceiveStamped(client->get(), buf, sizeof(buf));
  const MonoTime returned = RealClock::SteadyNow();
  ASSERT_EQ(r.bytes, 4);
  const MonoTime arrival = dating.Dated(client->get(), returned, r.kernel_stamp);
  EXPECT_LE(arrival, sent + absl::Milliseconds(5))
      << "dated " << absl::FormatDuration(returned - arrival) << " before the read";
  EXPECT_GE(arrival, before - absl::Milliseconds(5)) << "dated before the bytes were sent";
}

TEST(ReadDatingKernelTest, AClockThatDoesNotFollowTheHostsIgnoresKernelStamps) {
  testing::FakeClock clock;
  ReadDating dating(clock);
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  UniqueFd reader(fds[0]), writer(fds[1]);
  ASSERT_EQ(write(writer.get(), "x", 1), 1);
  ASSERT_TRUE(dating.AwaitReadable(reader.get(), absl::Seconds(1)).value_or(false));
  char c;
  ASSERT_EQ(read(reader.get(), &c, 1), 1);
  const MonoTime now = clock.Monotonic();
  EXPECT_EQ(dating.Dated(reader.get(), now, absl::Now() - absl::Milliseconds(500)), now);
}

}  // namespace
}  // namespace legd::net
