#include "server/app/systemd_notifier.h"

#include <unistd.h>

#include <cstdlib>
#include <string>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "tests/testing/notify_socket.h"

namespace legd::app {
namespace {

// Sets (or with nullptr unsets) an environment variable for one test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (had_old()) {
      setenv(name_, old_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  bool had_old() const { return !old_.empty(); }
  const char* name_;
  std::string old_;
};

TEST(SystemdNotifierTest, OutsideSystemdEverythingIsAQuietNoOp) {
  ScopedEnv socket("NOTIFY_SOCKET", nullptr);
  ScopedEnv usec("WATCHDOG_USEC", nullptr);
  auto n = SystemdNotifier::FromEnvironment();
  ASSERT_TRUE(n.ok()) << n.status();
  EXPECT_FALSE(n->active());
  EXPECT_FALSE(n->watchdog_timeout().has_value());
  EXPECT_TRUE(n->Ready("serving").ok());
  EXPECT_TRUE(n->Watchdog().ok());
  EXPECT_TRUE(n->Stopping().ok());
}

TEST(SystemdNotifierTest, SendsTheProtocolsMessagesToTheSocket) {
  testing::NotifySocket listener;
  ASSERT_TRUE(listener.bound());
  ScopedEnv socket("NOTIFY_SOCKET", listener.path().c_str());
  ScopedEnv usec("WATCHDOG_USEC", nullptr);
  auto n = SystemdNotifier::FromEnvironment();
  ASSERT_TRUE(n.ok()) << n.status();
  EXPECT_TRUE(n->active());
  ASSERT_TRUE(n->Ready("serving gRPC on 127.0.0.1:1").ok());
  EXPECT_EQ(listener.Receive(), "READY=1\nSTATUS=serving gRPC on 127.0.0.1:1");
  // A status of two lines would start a second assignment.
  ASSERT_TRUE(n->Status("one\ntwo").ok());
  EXPECT_EQ(listener.Receive(), "STATUS=one two");
  ASSERT_TRUE(n->Watchdog().ok());
  EXPECT_EQ(listener.Receive(), "WATCHDOG=1");
  ASSERT_TRUE(n->Stopping().ok());
  EXPECT_EQ(listener.Receive(), "STOPPING=1\nSTATUS=stopping");
}

TEST(SystemdNotifierTest, ASocketThatIsGoneIsAnError) {
  ScopedEnv socket("NOTIFY_SOCKET", "/nonexistent/legd/notify");
  auto n = SystemdNotifier::FromEnvironment();
  ASSERT_TRUE(n.ok()) << n.status();
  const absl::Status s = n->Watchdog();
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(s.message().find("NOTIFY_SOCKET"), std::string::npos) << s;
}

TEST(SystemdNotifierTest, TheWatchdogTimeoutComesFromTheEnvironmentForThisProcessOnly) {
  ScopedEnv usec("WATCHDOG_USEC", "2000000");
  {
    ScopedEnv pid("WATCHDOG_PID", nullptr);
    auto n = SystemdNotifier::FromEnvironment();
    ASSERT_TRUE(n.ok()) << n.status();
    ASSERT_TRUE(n->watchdog_timeout().has_value());
    EXPECT_EQ(*n->watchdog_timeout(), absl::Seconds(2));
  }
  {
    const std::string self = absl::StrCat(getpid());
    ScopedEnv pid("WATCHDOG_PID", self.c_str());
    auto n = SystemdNotifier::FromEnvironment();
    ASSERT_TRUE(n.ok()) << n.status();
    EXPECT_EQ(n->watchdog_timeout(), absl::Seconds(2));
  }
  {
    // Meant for another process (legd started by a script under systemd).
    const std::string other = absl::StrCat(getpid() + 1);
    ScopedEnv pid("WATCHDOG_PID", other.c_str());
    auto n = SystemdNotifier::FromEnvironment();
    ASSERT_TRUE(n.ok()) << n.status();
    EXPECT_FALSE(n->watchdog_timeout().has_value());
  }
}

TEST(SystemdNotifierTest, ATimeoutTooShortForTheMotionLoopIsRefused) {
  ScopedEnv pid("WATCHDOG_PID", nullptr);
  ScopedEnv usec("WATCHDOG_USEC", "50000");  // WatchdogSec=50ms
  auto n = SystemdNotifier::FromEnvironment();
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(n.status().message().find("WATCHDOG_USEC=50000"), std::string::npos) << n.status();
  ScopedEnv enough("WATCHDOG_USEC", "200000");
  EXPECT_TRUE(SystemdNotifier::FromEnvironment().ok());
}

TEST(SystemdNotifierTest, ATimeoutSystemdWouldNeverSetIsRefusedNamingIt) {
  ScopedEnv pid("WATCHDOG_PID", nullptr);
  ScopedEnv usec("WATCHDOG_USEC", "two seconds");
  auto n = SystemdNotifier::FromEnvironment();
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(n.status().message().find("WATCHDOG_USEC=two seconds"), std::string::npos)
      << n.status();
}

}  // namespace
}  // namespace legd::app
