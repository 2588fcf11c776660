#include "server/rpc/following_commands.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "proto/status_details.h"
#include "server/rpc/request_validation.h"

namespace legd::rpc {
namespace {

// Records what the commands asked of following.
class RecordingControl final : public FollowingControlInterface {
 public:
  absl::Status LockTrack(uint64_t id) override {
    calls.push_back("lock " + std::to_string(id));
    return id == 7 ? absl::OkStatus() : absl::NotFoundError("no confirmed person with that id");
  }
  absl::Status LockNearest() override {
    calls.push_back("lock nearest");
    return nobody_near ? absl::NotFoundError("nobody in range") : absl::OkStatus();
  }
  void Release() override { calls.push_back("release"); }
  void SetEnabled(bool on) override { calls.push_back(on ? "follow on" : "follow off"); }
  absl::Status SetEmergencyStop(bool on, const std::string& reason) override {
    calls.push_back(on ? "estop " + reason : "estop clear");
    return absl::OkStatus();
  }
  following::LockSnapshot Snapshot() const override { return {}; }

  std::vector<std::string> calls;
  bool nobody_near = false;
};

TEST(FollowingCommandsTest, ALockIsCheckedBeforeFollowingIsAsked) {
  RecordingControl control;
  FollowingCommands commands(&control);
  v1::LockTargetRequest none;
  absl::Status s = commands.LockTarget(none);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  ASSERT_EQ(FieldViolationsOf(s).size(), 1u);
  EXPECT_EQ(FieldViolationsOf(s)[0].first, "target");
  v1::LockTargetRequest zero;
  zero.set_track_id(0);
  EXPECT_EQ(FieldViolationsOf(commands.LockTarget(zero))[0].first, "track_id");
  EXPECT_TRUE(control.calls.empty()) << "a refused request must not reach following";

  v1::LockTargetRequest seven;
  seven.set_track_id(7);
  EXPECT_TRUE(commands.LockTarget(seven).ok());
  EXPECT_EQ(control.calls, std::vector<std::string>{"lock 7"});
}

TEST(FollowingCommandsTest, NotFoundCarriesItsReason) {
  RecordingControl control;
  FollowingCommands commands(&control);
  v1::LockTargetRequest eight;
  eight.set_track_id(8);
  absl::Status s = commands.LockTarget(eight);
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(ReasonOf(s), kReasonTrackNotFound);
  control.nobody_near = true;
  v1::LockTargetRequest nearest;
  nearest.set_nearest(true);
  s = commands.LockTarget(nearest);
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(ReasonOf(s), kReasonNoPersonNearby);
}

TEST(FollowingCommandsTest, AnEmergencyStopStopsFirstThenReportsABadReason) {
  RecordingControl control;
  FollowingCommands commands(&control);
  v1::EmergencyStopRequest stop;
  stop.set_reason(std::string(kMaxReasonBytes + 10, 'x'));
  const absl::Status s = commands.EmergencyStop(stop);
  ASSERT_EQ(control.calls.size(), 1u);
  EXPECT_EQ(control.calls[0].rfind("estop ", 0), 0u) << "the robot stops despite the bad field";
  EXPECT_LE(control.calls[0].size(), std::string("estop ").size() + kMaxReasonBytes)
      << "the reason logged is bounded";
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(FieldViolationsOf(s)[0].first, "reason");
  commands.ClearEmergencyStop();
  EXPECT_EQ(control.calls.back(), "estop clear");
}

TEST(FollowingCommandsTest, ReleaseAndFollowingReachFollowing) {
  RecordingControl control;
  FollowingCommands commands(&control);
  commands.ReleaseTarget();
  v1::SetFollowingRequest on;
  on.set_enabled(true);
  commands.SetFollowing(on);
  commands.SetFollowing(v1::SetFollowingRequest());
  EXPECT_EQ(control.calls, (std::vector<std::string>{"release", "follow on", "follow off"}));
}

}  // namespace
}  // namespace legd::rpc
