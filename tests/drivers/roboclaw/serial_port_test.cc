// The serial port on a pseudo-terminal: deadlines on writes that cannot drain
// and answers read by a late reader.

#include "drivers/roboclaw/serial_port.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <optional>

#include "gtest/gtest.h"
#include "tests/drivers/roboclaw/roboclaw_test_util.h"

namespace legd::roboclaw {
namespace {

using testing::Bytes;
using testing::kWriteTimeout;

// A pseudo-terminal: `master` is the device's end, `port` legd's.
void OpenPty(int* master, std::optional<SerialPort>* port) {
  *master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(*master, 0);
  ASSERT_EQ(grantpt(*master), 0);
  ASSERT_EQ(unlockpt(*master), 0);
  auto opened = SerialPort::Open(ptsname(*master), 115200);
  ASSERT_TRUE(opened.ok()) << opened.status();
  port->emplace(std::move(*opened));
}

// A port whose other end stops reading fills its buffer: the write gives
// up at its deadline with DEADLINE_EXCEEDED instead of hanging the loop.
TEST(SerialPortTest, APortThatStopsDrainingFailsTheWriteAtItsDeadline) {
  int master = -1;
  std::optional<SerialPort> port;
  ASSERT_NO_FATAL_FAILURE(OpenPty(&master, &port));
  // Nobody reads the master side: a megabyte cannot drain.
  const std::vector<uint8_t> lots(1 << 20, 0x55);
  const absl::Time start = absl::Now();
  const absl::Status s = port->Write(lots, absl::Milliseconds(50));
  EXPECT_EQ(s.code(), absl::StatusCode::kDeadlineExceeded) << s;
  EXPECT_LT(absl::Now() - start, absl::Seconds(5)) << "bounded, not a hang";
  close(master);
}

// A reader the loaded host wakes after its deadline still takes the answer
// that came in time (a RoboClaw ack sitting in the buffer is not "missing").
// A zero timeout is the extreme case: the deadline has passed at the call.
TEST(SerialPortTest, AnAnswerThatCameInTimeIsReadEvenWhenTheReaderIsLate) {
  int master = -1;
  std::optional<SerialPort> port;
  ASSERT_NO_FATAL_FAILURE(OpenPty(&master, &port));
  const uint8_t answer[] = {0xFF, 0x12, 0x34};
  ASSERT_EQ(write(master, answer, sizeof(answer)), static_cast<ssize_t>(sizeof(answer)));
  // The pty hands the bytes over asynchronously: late reads are retried
  // (bounded) until all came. The old reader returned nothing every time.
  std::vector<uint8_t> got;
  for (int i = 0; i < 2000 && got.size() < 3; ++i) {
    auto some = port->Read(3 - got.size(), absl::ZeroDuration());
    ASSERT_TRUE(some.ok()) << some.status();
    got.insert(got.end(), some->begin(), some->end());
    if (got.size() < 3) absl::SleepFor(absl::Milliseconds(1));
  }
  EXPECT_EQ(got, Bytes({0xFF, 0x12, 0x34}));
  // Nothing waiting and the deadline passed: an empty answer, at once.
  auto none = port->Read(1, absl::ZeroDuration());
  ASSERT_TRUE(none.ok()) << none.status();
  EXPECT_TRUE(none->empty());
  close(master);
}

}  // namespace
}  // namespace legd::roboclaw
