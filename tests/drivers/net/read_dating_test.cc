// ReadDating over a real socket pair on a fake clock. Bytes that come
// while the reader waits are sent by ArriveWhileBlocked once the reader is
// asleep in poll, so each case takes the same path every run.

#include "drivers/net/read_dating.h"

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <string>

#include "drivers/net/socket.h"
#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/arrive_while_blocked.h"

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
  MonoTime ReadAfterIdleWait(ReadDating& dating, size_t bytes, int wake_ms, size_t max, int returned_ms) {
    testing::ArriveWhileBlocked arrive([&] {
      SetTime(wake_ms);
      Send(bytes);
    });
    const MonoTime date = ReadOnce(dating, max, returned_ms);
    EXPECT_TRUE(arrive.arrived()) << "the reader never waited";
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

TEST_F(ReadDatingTest, AnIdleLookDatesTheEmptySocketFromBeforeItLooked) {
  ReadDating dating(clock_);
  SetTime(7);
  auto readable = dating.AwaitReadable(reader_.get(), absl::ZeroDuration());
  ASSERT_TRUE(readable.ok());
  EXPECT_FALSE(*readable);
  Send(50);  // after the look: dated from it, never later
  EXPECT_EQ(ReadOnce(dating, 100, 30), At(7));
}

}  // namespace
}  // namespace legd::net
