#include "server/recording/frame_recorder.h"

#include <cmath>
#include <filesystem>

#include "foxglove/FrameTransform.pb.h"
#include "foxglove/LaserScan.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "server/config/config_loader.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/mcap_read.h"
#include "tests/testing/subprocess.h"

namespace legd::recording {
namespace {

namespace fs = std::filesystem;
using ::testing::Contains;
using ::testing::Pair;

v1::DaemonConfig Defaults() {
  v1::DaemonConfig c;
  MaterializeDefaults(&c);
  c.mutable_robot()->set_sensor_x_m(0.2);
  c.mutable_robot()->set_sensor_yaw_rad(0.1);
  return c;
}

LaserScan Scan(absl::Time t) {
  LaserScan s;
  s.acquisition_time = t;
  s.angle_min_rad = -1;
  s.angle_increment_rad = 0.01;
  s.range_max_m = 30;
  s.ranges_m.assign(201, 3.0f);
  s.ranges_m[5] = std::numeric_limits<float>::infinity();  // no echo
  s.ranges_m[6] = std::nanf("");                           // missing
  s.beam_time_offset_s.assign(201, 0.0f);
  s.beam_time_offset_s.back() = 0.02f;
  return s;
}

class FrameRecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir();
    recording_.set_path(dir_ + "/run.mcap");
    MaterializeDefaults(&recording_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void PublishOneOfEach() {
    pipeline::PipelineOutput out;
    tracking::TrackedPerson p;
    p.id = 7;
    p.state = tracking::PersonState::kConfirmed;
    p.sensor_x = p.x = 2;
    p.sensor_y = p.y = 1;
    p.vx = 1;
    out.people.push_back(p);
    const absl::Time t = clock_.Now() - absl::Milliseconds(30);
    hub_.OnScan(Scan(t), 1, 11, pose_, out, clock_.Now());
    following::LockSnapshot lock;
    lock.lock.state = following::LockState::kLocked;
    lock.lock.track_id = 7;
    lock.scan_sequence = 1;
    lock.scan_acquisition_time = t;
    hub_.OnTargetLock(lock);
    following::VelocitySetpoint sp;
    sp.scan_sequence = 1;
    sp.scan_acquisition_time = t;
    sp.linear_mps = 0.5;
    hub_.OnSetpoint(sp);
  }

  std::string dir_;
  v1::RecordingConfig recording_;
  legd::testing::FakeClock clock_;
  std::unique_ptr<metrics::Registry> metrics_ = metrics::CreateNullRegistry();
  const v1::DaemonConfig config_ = Defaults();
  daemon::ComponentRegistry components_{&clock_, metrics_.get()};
  rpc::LivePublisher hub_{config_.robot(), config_.following().lock(), &clock_, metrics_.get()};
  McapRecorder recorder_{&clock_, metrics_.get()};
  FrameRecorder frames_{config_, &clock_, &hub_, &components_, &recorder_};
  const Rigid2 pose_{1.0, 2.0, 0.5};  // the sensor in odom
};

TEST_F(FrameRecorderTest, RecordsEveryStreamAsLegdAndFoxgloveChannels) {
  components_.Set("source", v1::COMPONENT_STATE_RUNNING, "r2000");
  ASSERT_TRUE(frames_.Start(recording_).ok());
  PublishOneOfEach();
  components_.Set("source", v1::COMPONENT_STATE_DEGRADED, "late scans");
  ASSERT_TRUE(frames_.Stop().ok());
  EXPECT_EQ(hub_.scans().num_subscribers(), 0u);

  const auto got = testing::ReadMcap(dir_ + "/run_0.mcap");
  ASSERT_TRUE(got.has_summary) << ::testing::PrintToString(got.problems);
  for (const auto& spec : RecordingChannels(true)) {
    EXPECT_THAT(got.channels, Contains(Pair(spec.topic, spec.schema_name)));
  }
  for (const char* topic :
       {"/legd/scans", "/legd/leg_clusters", "/legd/tracks", "/legd/target_lock", "/legd/setpoints",
        "/scan", "/people", "/leg_clusters", "/target", "/stop_zone"}) {
    EXPECT_EQ(got.Count(topic), 1u) << topic;
  }

  // The scan as the gRPC stream sends it, with its odometry pose, and
  // free space (+inf) kept apart from missing points (NaN).
  v1::Scan scan;
  ASSERT_TRUE(scan.ParseFromString(got.On("/legd/scans")[0]->data));
  EXPECT_EQ(scan.scan_number(), 11u);
  EXPECT_DOUBLE_EQ(scan.odometry_pose().x_m(), 1.0);
  EXPECT_DOUBLE_EQ(scan.odometry_pose().yaw_rad(), 0.5);
  EXPECT_TRUE(std::isinf(scan.ranges_m(5)));
  EXPECT_TRUE(std::isnan(scan.ranges_m(6)));
  // Logged when legd published it, published at the scan's time.
  EXPECT_EQ(got.On("/legd/scans")[0]->log_time_ns,
            static_cast<uint64_t>(absl::ToUnixNanos(clock_.Now())));
  EXPECT_EQ(got.On("/legd/scans")[0]->publish_time_ns,
            static_cast<uint64_t>(absl::ToUnixNanos(clock_.Now() - absl::Milliseconds(30))));

  foxglove::LaserScan fox;
  ASSERT_TRUE(fox.ParseFromString(got.On("/scan")[0]->data));
  EXPECT_EQ(fox.frame_id(), "laser");
  EXPECT_EQ(fox.ranges_size(), 201);
  EXPECT_NEAR(fox.end_angle(), 1.0, 1e-9);

  // laser -> base (the mounting) and base -> odom (the odometry).
  const auto tf = got.On("/tf");
  ASSERT_EQ(tf.size(), 2u);
  foxglove::FrameTransform mount, odom;
  ASSERT_TRUE(mount.ParseFromString(tf[0]->data));
  ASSERT_TRUE(odom.ParseFromString(tf[1]->data));
  EXPECT_EQ(mount.parent_frame_id(), "base_link");
  EXPECT_EQ(mount.child_frame_id(), "laser");
  EXPECT_NEAR(mount.translation().x(), 0.2, 1e-12);
  EXPECT_EQ(odom.parent_frame_id(), "odom");
  EXPECT_EQ(odom.child_frame_id(), "base_link");
  // base = sensor * mount^-1: the base 0.2 m behind the sensor, turned by 0.4.
  EXPECT_NEAR(odom.translation().x(), 1.0 - 0.2 * std::cos(0.4), 1e-9);
  EXPECT_NEAR(odom.translation().y(), 2.0 - 0.2 * std::sin(0.4), 1e-9);
  EXPECT_NEAR(2 * std::atan2(odom.rotation().z(), odom.rotation().w()), 0.4, 1e-9);

  foxglove::SceneUpdate people;
  ASSERT_TRUE(people.ParseFromString(got.On("/people")[0]->data));
  ASSERT_EQ(people.deletions_size(), 1);
  EXPECT_EQ(people.deletions(0).type(), foxglove::SceneEntityDeletion::ALL);
  ASSERT_EQ(people.entities_size(), 1);
  EXPECT_EQ(people.entities(0).id(), "person/7");
  EXPECT_EQ(people.entities(0).frame_id(), "base_link");

  // Every component at the start, then each change.
  std::vector<std::string> states;
  for (const auto* m : got.On("/legd/status")) {
    v1::ComponentStatus s;
    ASSERT_TRUE(s.ParseFromString(m->data));
    states.push_back(s.name() + "=" + v1::ComponentState_Name(s.state()));
  }
  EXPECT_THAT(states, ::testing::ElementsAre("recording=COMPONENT_STATE_RUNNING",
                                             "source=COMPONENT_STATE_RUNNING",
                                             "source=COMPONENT_STATE_DEGRADED"));
  EXPECT_EQ(components_.Snapshot()[0].state, v1::COMPONENT_STATE_STOPPED);
}

TEST_F(FrameRecorderTest, WithoutFoxgloveChannelsRecordsLegdsOnly) {
  recording_.set_foxglove_channels(false);
  ASSERT_TRUE(frames_.Start(recording_).ok());
  PublishOneOfEach();
  ASSERT_TRUE(frames_.Stop().ok());
  const auto got = testing::ReadMcap(dir_ + "/run_0.mcap");
  EXPECT_EQ(got.channels.size(), 6u);
  EXPECT_EQ(got.Count("/scan"), 0u);
  EXPECT_EQ(got.Count("/legd/scans"), 1u);
}

TEST_F(FrameRecorderTest, AFileThatCannotBeCreatedIsAnErrorAndAFailedComponent) {
  recording_.set_path(dir_ + "/missing/run.mcap");
  const absl::Status s = frames_.Start(recording_);
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(components_.Snapshot()[0].state, v1::COMPONENT_STATE_FAILED);
  EXPECT_EQ(hub_.scans().num_subscribers(), 0u);
  PublishOneOfEach();  // nothing listens, nothing breaks
}

// A recording that ends by itself (here: its budget reached with
// when_full STOP) is a FAILED component and stops costing the scan thread.
TEST_F(FrameRecorderTest, ARecordingThatEndsByItselfFailsAndUnsubscribes) {
  recording_.set_compression(v1::RECORDING_COMPRESSION_NONE);
  recording_.set_chunk_size_bytes(16 << 10);
  recording_.set_split_size_bytes(64 << 10);
  recording_.set_max_total_bytes(200 << 10);
  recording_.set_when_full(v1::RECORDING_WHEN_FULL_STOP);
  ASSERT_TRUE(frames_.Start(recording_).ok());
  const absl::Time until = absl::Now() + absl::Seconds(30);
  while (components_.Snapshot()[0].state == v1::COMPONENT_STATE_RUNNING && absl::Now() < until) {
    PublishOneOfEach();
    clock_.Advance(absl::Milliseconds(20));
  }
  EXPECT_EQ(components_.Snapshot()[0].state, v1::COMPONENT_STATE_FAILED);
  EXPECT_THAT(components_.Snapshot()[0].detail, ::testing::HasSubstr("max_total_bytes"));
  EXPECT_EQ(hub_.scans().num_subscribers(), 0u);
  EXPECT_EQ(hub_.setpoints().num_subscribers(), 0u);
  EXPECT_EQ(frames_.Stop().code(), absl::StatusCode::kResourceExhausted);
  // And the next recording starts clean: one subscriber per topic.
  recording_.set_path(dir_ + "/next.mcap");
  recording_.set_when_full(v1::RECORDING_WHEN_FULL_DELETE_OLDEST);
  ASSERT_TRUE(frames_.Start(recording_).ok());
  EXPECT_EQ(hub_.scans().num_subscribers(), 1u);
  ASSERT_TRUE(frames_.Stop().ok());
}

TEST_F(FrameRecorderTest, ATimeInThePathNamesEachRecordingByItsStart) {
  EXPECT_EQ(ExpandRecordingPath("/r/run-{time}.mcap", absl::FromUnixSeconds(1'700'000'000)),
            "/r/run-20231114T221320Z.mcap");
  EXPECT_EQ(ExpandRecordingPath("/r/run.mcap", absl::FromUnixSeconds(1'700'000'000)),
            "/r/run.mcap");
  recording_.set_path(dir_ + "/run-{time}.mcap");
  ASSERT_TRUE(frames_.Start(recording_).ok());
  ASSERT_TRUE(frames_.Stop().ok());
  // The same configured path a second later is a new recording, not a refusal.
  clock_.Advance(absl::Seconds(1));
  ASSERT_TRUE(frames_.Start(recording_).ok());
  EXPECT_EQ(frames_.status().path, dir_ + "/run-20231114T221321Z.mcap");
  ASSERT_TRUE(frames_.Stop().ok());
  EXPECT_TRUE(fs::exists(dir_ + "/run-20231114T221320Z_0.mcap"));
  EXPECT_TRUE(fs::exists(dir_ + "/run-20231114T221321Z_0.mcap"));
}

TEST_F(FrameRecorderTest, StartingTwiceIsRefusedAndARecordingCanFollowAnother) {
  ASSERT_TRUE(frames_.Start(recording_).ok());
  EXPECT_EQ(frames_.Start(recording_).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(components_.Snapshot()[0].state, v1::COMPONENT_STATE_RUNNING);
  ASSERT_TRUE(frames_.Stop().ok());
  recording_.set_path(dir_ + "/second.mcap");
  ASSERT_TRUE(frames_.Start(recording_).ok());
  PublishOneOfEach();
  ASSERT_TRUE(frames_.Stop().ok());
  EXPECT_EQ(testing::ReadMcap(dir_ + "/second_0.mcap").Count("/legd/scans"), 1u);
}

}  // namespace
}  // namespace legd::recording
