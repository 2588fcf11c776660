// The motion loop's handling of motor faults: zero while the motors fail,
// the fault cleared only after they have been healthy for a while.

#include "server/app/following_runner.h"

#include <atomic>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "server/config/config_validator.h"
#include "server/testing/fake_clock.h"

namespace legd {
namespace {

// Fails every call while `fail_every` is 1, every n-th call for n > 1, none
// for 0.
class FlakyMotors final : public motors::MotorInterface {
 public:
  explicit FlakyMotors(std::atomic<int>* fail_every) : fail_every_(fail_every) {}
  absl::Status SetWheelSpeeds(double, double) override {
    const int n = fail_every_->load();
    if (n > 0 && ++calls_ % n == 0) return absl::UnavailableError("roboclaw is gone");
    return absl::OkStatus();
  }
  std::string Describe() const override { return "flaky"; }

 private:
  std::atomic<int>* fail_every_;
  int calls_ = 0;
};

class FollowingRunnerTest : public ::testing::Test {
 protected:
  FollowingRunnerTest() : metrics_(metrics::CreateNullRegistry()), components_(&clock_, metrics_.get()) {
    v1::DaemonConfig config;
    MaterializeDefaults(&config);
    runner_ = std::make_unique<FollowingRunner>(config.following(), config.robot(), std::make_unique<FlakyMotors>(&fail_every_),
                                                &clock_, metrics_.get(), &components_);
    runner_->Start();
  }

  v1::ComponentState Motors() const {
    for (const auto& e : components_.Snapshot()) {
      if (e.name == "motors") return e.state;
    }
    return v1::COMPONENT_STATE_UNSPECIFIED;
  }
  // Bounded wait (real time: the loop runs every 10 ms) for `state`.
  bool WaitFor(v1::ComponentState state) const {
    for (int i = 0; i < 500 && Motors() != state; ++i) absl::SleepFor(absl::Milliseconds(5));
    return Motors() == state;
  }

  // Bounded wait for the motion loop's next commands to carry (or not) the
  // driver-fault reason.
  bool WaitForFaultReason(bool faulted) const {
    const auto is = [&] { return (runner_->LastSent().limit_reason == following::LimitReason::kDriverFault) == faulted; };
    for (int i = 0; i < 500 && !is(); ++i) absl::SleepFor(absl::Milliseconds(5));
    return is();
  }

  testing::FakeClock clock_;
  std::unique_ptr<metrics::Registry> metrics_;
  ComponentRegistry components_;
  std::atomic<int> fail_every_{0};
  std::unique_ptr<FollowingRunner> runner_;
};

TEST_F(FollowingRunnerTest, AMotorFaultClearsOnceTheMotorsStayHealthy) {
  ASSERT_TRUE(WaitFor(v1::COMPONENT_STATE_RUNNING));
  fail_every_ = 1;
  ASSERT_TRUE(WaitFor(v1::COMPONENT_STATE_FAILED));
  EXPECT_TRUE(WaitForFaultReason(true));
  EXPECT_EQ(runner_->LastSent().linear_mps, 0);
  fail_every_ = 0;
  // Healthy, but not yet for 0.5 s of the daemon's clock.
  absl::SleepFor(absl::Milliseconds(100));
  clock_.Advance(absl::Milliseconds(300));
  absl::SleepFor(absl::Milliseconds(100));
  EXPECT_EQ(Motors(), v1::COMPONENT_STATE_FAILED);
  clock_.Advance(absl::Milliseconds(300));
  EXPECT_TRUE(WaitFor(v1::COMPONENT_STATE_RUNNING));
  EXPECT_TRUE(WaitForFaultReason(false));
}

TEST_F(FollowingRunnerTest, IntermittentErrorsKeepTheFault) {
  ASSERT_TRUE(WaitFor(v1::COMPONENT_STATE_RUNNING));
  // As with the E-stop bit, seen on every tenth command (the status read).
  fail_every_ = 10;
  ASSERT_TRUE(WaitFor(v1::COMPONENT_STATE_FAILED));
  for (int i = 0; i < 20; ++i) {
    // The daemon clock runs 2.5x real time here: an error every ~250 ms of
    // it, never the 500 ms of health that clears a fault.
    clock_.Advance(absl::Milliseconds(50));
    absl::SleepFor(absl::Milliseconds(20));
  }
  EXPECT_EQ(Motors(), v1::COMPONENT_STATE_FAILED);
  EXPECT_TRUE(WaitForFaultReason(true));
}

// Wheels with encoders whose travel the test sets.
class EncoderMotors final : public motors::MotorInterface {
 public:
  EncoderMotors(std::atomic<double>* left_m, std::atomic<double>* right_m) : left_m_(left_m), right_m_(right_m) {}
  absl::Status SetWheelSpeeds(double, double) override { return absl::OkStatus(); }
  std::string Describe() const override { return "encoders"; }
  absl::StatusOr<WheelTravel> ReadWheelTravel() override { return WheelTravel{left_m_->load(), right_m_->load()}; }

 private:
  std::atomic<double>* left_m_;
  std::atomic<double>* right_m_;
};

// Scans from a LiDAR without odometry of its own get the wheels' pose: the
// base's pose from the encoders, then where the LiDAR sits on the base.
TEST(FollowingRunnerOdometryTest, TheLidarsPoseIsTheBasesPoseThenTheMount) {
  testing::FakeClock clock;
  auto metrics = metrics::CreateNullRegistry();
  ComponentRegistry components(&clock, metrics.get());
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  config.mutable_robot()->set_sensor_x_m(0.2);
  config.mutable_robot()->set_sensor_yaw_rad(M_PI / 2);  // looking left
  std::atomic<double> left{0}, right{0};
  FollowingRunner runner(config.following(), config.robot(), std::make_unique<EncoderMotors>(&left, &right), &clock,
                         metrics.get(), &components);
  runner.Start();
  // Polls (the loop reads the encoders at 20 Hz) until the pose is near.
  const auto pose_near = [&](double x, double y, double yaw) {
    for (int i = 0; i < 300; ++i) {
      const auto p = runner.OdometryPose();
      if (p && std::hypot(p->x - x, p->y - y) < 1e-6 && std::abs(std::remainder(p->yaw - yaw, 2 * M_PI)) < 1e-6) {
        return true;
      }
      absl::SleepFor(absl::Milliseconds(5));
    }
    const auto p = runner.OdometryPose();
    ADD_FAILURE() << "pose " << (p ? absl::StrCat(p->x, ", ", p->y, ", ", p->yaw) : "none") << ", want " << x
                  << ", " << y << ", " << yaw;
    return false;
  };
  EXPECT_TRUE(pose_near(0.2, 0, M_PI / 2)) << "at the start: the mount itself";
  left = 1.0;
  right = 1.0;  // one metre straight on
  EXPECT_TRUE(pose_near(1.2, 0, M_PI / 2));
  // A quarter turn left on the spot: the LiDAR swings round the base.
  const double half_track = config.following().controller().track_width_m() / 2;
  left = 1.0 - half_track * M_PI / 2;
  right = 1.0 + half_track * M_PI / 2;
  EXPECT_TRUE(pose_near(1.0, 0.2, M_PI));
  runner.Stop();
}

}  // namespace
}  // namespace legd
