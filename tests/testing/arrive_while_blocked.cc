#include "tests/testing/arrive_while_blocked.h"

#include <sys/syscall.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace legd::testing {

bool BlockedInPoll(pid_t tid) {
  const std::string dir = absl::StrCat("/proc/self/task/", tid, "/");
  std::ifstream stat(dir + "stat");
  std::string line;
  std::getline(stat, line);
  // "pid (comm) S ...": the name may hold spaces and parentheses.
  const size_t close = line.rfind(')');
  if (close == std::string::npos || close + 2 >= line.size() || line[close + 2] != 'S')
    return false;
  std::ifstream syscall_file(dir + "syscall");
  long number = -1;
  syscall_file >> number;
  return number == SYS_poll || number == SYS_ppoll;
}

ArriveWhileBlocked::ArriveWhileBlocked(std::function<void()> arrive)
    : reader_(gettid()), thread_([this, arrive = std::move(arrive)] {
        for (const absl::Time end = absl::Now() + absl::Seconds(10); absl::Now() < end;
             absl::SleepFor(absl::Microseconds(200))) {
          if (BlockedInPoll(reader_)) {
            arrive();
            arrived_ = true;
            return;
          }
        }
      }) {}

ArriveWhileBlocked::~ArriveWhileBlocked() {
  if (thread_.joinable()) thread_.join();
}

bool ArriveWhileBlocked::Arrived() {
  if (thread_.joinable()) thread_.join();
  return arrived_;
}

}  // namespace legd::testing
