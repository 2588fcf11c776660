// A fed scan becomes the frame legd runs, or is refused naming its field.

#include "drivers/source/scan_message.h"

#include <cmath>
#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::source {
namespace {

using ::testing::HasSubstr;

const absl::Time kWall = absl::FromUnixSeconds(1700000000);
const MonoTime kArrival = MonoTime() + absl::Seconds(42);

v1::PublishScansRequest Good() {
  v1::PublishScansRequest r;
  v1::Scan* s = r.mutable_scan();
  s->set_scan_number(7);
  s->set_angle_min_rad(-M_PI / 2);
  s->set_angle_increment_rad(M_PI / 180);
  s->set_range_min_m(0.05);
  s->set_range_max_m(20);
  for (int i = 0; i < 181; ++i)
    s->add_ranges_m(i == 90 ? std::numeric_limits<float>::quiet_NaN() : 2.0f);
  s->set_scan_duration_s(0.025);
  s->mutable_acquisition_time()->set_seconds(1600000000);
  s->mutable_acquisition_time()->set_nanos(500000000);
  return r;
}

TEST(IngestScanTest, AGoodScanKeepsItsFieldsAndIsAgedFromItsArrival) {
  v1::PublishScansRequest r = Good();
  r.mutable_odometry_pose()->set_x_m(1.5);
  r.mutable_odometry_pose()->set_yaw_rad(0.25);
  auto f = ScanFrameFromMessage(r, "laser", kWall, kArrival);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->scan.sequence, 7u);
  EXPECT_EQ(f->scan.ranges_m.size(), 181u);
  EXPECT_TRUE(std::isnan(f->scan.ranges_m[90]));
  EXPECT_DOUBLE_EQ(f->scan.angle_increment_rad, M_PI / 180);
  EXPECT_EQ(f->scan.acquisition_time, absl::FromUnixMillis(1600000000500));
  EXPECT_EQ(f->completed_time, f->scan.acquisition_time + absl::Milliseconds(25));
  ASSERT_EQ(f->scan.beam_time_offset_s.size(), 181u);
  EXPECT_FLOAT_EQ(f->scan.beam_time_offset_s.back(), 0.025f);
  EXPECT_EQ(f->arrival, kArrival);
  ASSERT_TRUE(f->sensor_pose.has_value());
  EXPECT_EQ(f->sensor_pose->x, 1.5);
  EXPECT_EQ(f->sensor_pose->yaw, 0.25);
  EXPECT_FALSE(f->annotated);
}

TEST(IngestScanTest, AnUndatedScanIsDatedOnArrivalAndWithoutPoseHasNone) {
  v1::PublishScansRequest r = Good();
  r.mutable_scan()->clear_acquisition_time();
  auto f = ScanFrameFromMessage(r, "laser", kWall, kArrival);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->scan.acquisition_time, kWall);
  EXPECT_EQ(f->completed_time, absl::InfinitePast());
  EXPECT_FALSE(f->sensor_pose.has_value());
}

TEST(IngestScanTest, BadScansNameTheirField) {
  const struct {
    const char* says;
    void (*spoil)(v1::PublishScansRequest*);
  } cases[] = {
      {"ranges_m", [](v1::PublishScansRequest* r) { r->mutable_scan()->clear_ranges_m(); }},
      {"ranges_m",
       [](v1::PublishScansRequest* r) {
         r->mutable_scan()->mutable_ranges_m()->Resize(100001, 1.0f);
       }},
      {"angle_min_rad",
       [](v1::PublishScansRequest* r) { r->mutable_scan()->set_angle_min_rad(NAN); }},
      {"angle_increment_rad",
       [](v1::PublishScansRequest* r) { r->mutable_scan()->set_angle_increment_rad(0); }},
      {"angle_increment_rad",
       [](v1::PublishScansRequest* r) { r->mutable_scan()->set_angle_increment_rad(INFINITY); }},
      {"angle_increment_rad",
       [](v1::PublishScansRequest* r) { r->mutable_scan()->set_angle_increment_rad(1e-300); }},
      {"counter-clockwise",
       [](v1::PublishScansRequest* r) { r->mutable_scan()->set_angle_increment_rad(-0.01); }},
      {"more than a turn",
       [](v1::PublishScansRequest* r) { r->mutable_scan()->set_angle_increment_rad(0.1); }},
      {"range_min_m", [](v1::PublishScansRequest* r) { r->mutable_scan()->set_range_min_m(-1); }},
      {"range_max_m", [](v1::PublishScansRequest* r) { r->mutable_scan()->set_range_max_m(0.01); }},
      {"range_max_m",
       [](v1::PublishScansRequest* r) { r->mutable_scan()->set_range_max_m(INFINITY); }},
      {"intensities", [](v1::PublishScansRequest* r) { r->mutable_scan()->add_intensities(1); }},
      {"scan_duration_s",
       [](v1::PublishScansRequest* r) { r->mutable_scan()->set_scan_duration_s(-0.1); }},
      {"frame_id",
       [](v1::PublishScansRequest* r) { r->mutable_scan()->set_frame_id("rear_laser"); }},
      {"acquisition_time",
       [](v1::PublishScansRequest* r) {
         r->mutable_scan()->mutable_acquisition_time()->set_nanos(-1);
       }},
      {"odometry_pose",
       [](v1::PublishScansRequest* r) { r->mutable_odometry_pose()->set_y_m(NAN); }},
      {"odometry_pose",
       [](v1::PublishScansRequest* r) { r->mutable_odometry_pose()->set_x_m(1e300); }},
      {"odometry_pose",
       [](v1::PublishScansRequest* r) { r->mutable_odometry_pose()->set_yaw_rad(1e9); }},
  };
  for (const auto& c : cases) {
    v1::PublishScansRequest r = Good();
    c.spoil(&r);
    auto f = ScanFrameFromMessage(r, "laser", kWall, kArrival);
    EXPECT_EQ(f.status().code(), absl::StatusCode::kInvalidArgument) << c.says;
    EXPECT_THAT(f.status().message(), HasSubstr(c.says));
  }
}

TEST(IngestScanTest, ItsOwnFrameIdIsAccepted) {
  v1::PublishScansRequest r = Good();
  r.mutable_scan()->set_frame_id("laser");
  EXPECT_TRUE(ScanFrameFromMessage(r, "laser", kWall, kArrival).ok());
}

}  // namespace
}  // namespace legd::source
