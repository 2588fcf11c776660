#include "drivers/bag/ros2_messages.h"

#include <cmath>
#include <cstring>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::bag {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A sensor_msgs/msg/LaserScan as @foxglove/rosmsg2-serialization 3.1.0
// writes it: stamp 1 s 2 ns, frame "laser", angle_min -1, angle_max 1,
// angle_increment 0.5, time_increment 0, scan_time 0.1, range_min 0.1,
// range_max 10, ranges {1, 2, 3}, no intensities.
const std::vector<uint8_t> kLaserScan = {
    0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x06, 0x00, 0x00,
    0x00, 0x6c, 0x61, 0x73, 0x65, 0x72, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0xbf, 0x00, 0x00,
    0x80, 0x3f, 0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x00, 0x00, 0xcd, 0xcc, 0xcc, 0x3d, 0xcd,
    0xcc, 0xcc, 0x3d, 0x00, 0x00, 0x20, 0x41, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3f,
    0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x40, 0x40, 0x00, 0x00, 0x00, 0x00};

TEST(Ros2MessagesTest, DecodesALaserScanWrittenByAnotherLibrary) {
  auto m = DecodeLaserScan(kLaserScan);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ(m->frame_id, "laser");
  EXPECT_EQ(m->scan.acquisition_time, absl::FromUnixSeconds(1) + absl::Nanoseconds(2));
  EXPECT_EQ(m->scan.angle_min_rad, -1.0);
  EXPECT_EQ(m->scan.angle_increment_rad, 0.5);
  EXPECT_FLOAT_EQ(m->scan.range_min_m, 0.1f);
  EXPECT_EQ(m->scan.range_max_m, 10.0);
  EXPECT_THAT(m->scan.ranges_m, ElementsAre(1.0f, 2.0f, 3.0f));
  EXPECT_TRUE(m->scan.intensities.empty());
  EXPECT_TRUE(m->scan.beam_time_offset_s.empty());  // time_increment 0
}

TEST(Ros2MessagesTest, EveryTruncationIsAnErrorNamingTheType) {
  for (size_t n = 0; n < kLaserScan.size(); ++n) {
    auto m = DecodeLaserScan(absl::MakeConstSpan(kLaserScan.data(), n));
    ASSERT_FALSE(m.ok()) << n;
    EXPECT_THAT(m.status().message(), HasSubstr("sensor_msgs/msg/LaserScan")) << n;
  }
}

TEST(Ros2MessagesTest, IntensitiesMustBeOnePerRange) {
  std::vector<uint8_t> m = kLaserScan;
  m[68] = 1;  // one intensity for three ranges
  m.insert(m.end(), {0, 0, 0x80, 0x3f});
  auto s = DecodeLaserScan(m);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("one per range"));
}

TEST(Ros2MessagesTest, NonFiniteAnglesAreRefused) {
  std::vector<uint8_t> m = kLaserScan;
  m[34] = 0xc0;  // angle_increment: 0x7fc00000, a NaN
  m[35] = 0x7f;
  m[32] = m[33] = 0;
  auto s = DecodeLaserScan(m);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("must be numbers"));
}

TEST(Ros2MessagesTest, TimeIncrementGivesBeamTimes) {
  std::vector<uint8_t> m = kLaserScan;
  m[38] = 0x80;  // time_increment 1.0f (0x3f800000)
  m[39] = 0x3f;
  auto s = DecodeLaserScan(m);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_THAT(s->scan.beam_time_offset_s, ElementsAre(0.0f, 1.0f, 2.0f));
}

// A tf2_msgs/msg/TFMessage of one transform "map" -> "odom" by (1, 2, 3)
// and a quarter turn about z, laid out as XCDR1 puts it: the float64 start
// at offset 32 after the header (7 bytes of padding after "odom").
std::vector<uint8_t> OneTransform() {
  std::vector<uint8_t> m = {0, 1, 0,   0,   1,   0, 0, 0, 5, 0, 0,   0,   6,   0,   0, 0, 4, 0,
                            0, 0, 'm', 'a', 'p', 0, 5, 0, 0, 0, 'o', 'd', 'o', 'm', 0, 0, 0, 0};
  const double values[7] = {1, 2, 3, 0, 0, std::sqrt(0.5), std::sqrt(0.5)};
  const size_t at = m.size();
  m.resize(at + sizeof(values));
  std::memcpy(m.data() + at, values, sizeof(values));
  return m;
}

TEST(Ros2MessagesTest, DecodesTransforms) {
  auto t = DecodeTfMessage(OneTransform());
  ASSERT_TRUE(t.ok()) << t.status();
  ASSERT_EQ(t->size(), 1u);
  EXPECT_EQ((*t)[0].parent_frame, "map");
  EXPECT_EQ((*t)[0].child_frame, "odom");
  EXPECT_EQ((*t)[0].stamp, absl::FromUnixSeconds(5) + absl::Nanoseconds(6));
  EXPECT_EQ((*t)[0].pose.x, 1.0);
  EXPECT_EQ((*t)[0].pose.y, 2.0);
  EXPECT_NEAR((*t)[0].pose.yaw, M_PI / 2, 1e-12);
  std::vector<uint8_t> huge = OneTransform();
  huge[4] = 0xff;  // a count of 255 transforms in 92 bytes
  EXPECT_FALSE(DecodeTfMessage(huge).ok());
}

TEST(Ros2MessagesTest, OdometryAndPersonNeedTheirWholeLength) {
  // An Odometry is 724 bytes with frames "odom" and "base_link".
  std::vector<uint8_t> odom = {0, 1, 0,   0,   0,   0,   0,   0,   0,   0,   0,   0,  5,
                               0, 0, 0,   'o', 'd', 'o', 'm', 0,   0,   0,   0,   10, 0,
                               0, 0, 'b', 'a', 's', 'e', '_', 'l', 'i', 'n', 'k', 0};
  odom.resize(724, 0);
  const double x = 4.25;
  std::memcpy(odom.data() + 4 + 40, &x, sizeof(x));
  auto o = DecodeOdometry(odom);
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->pose.x, 4.25);
  odom.pop_back();
  auto short_odom = DecodeOdometry(odom);
  ASSERT_FALSE(short_odom.ok());
  EXPECT_THAT(short_odom.status().message(), HasSubstr("twist.covariance"));
  std::vector<uint8_t> person(4 + 56 + 4, 0);
  person[1] = 1;
  person[60] = 7;
  auto p = DecodePerson(person);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->id, 7u);
  person.pop_back();
  EXPECT_FALSE(DecodePerson(person).ok());
}

}  // namespace
}  // namespace legd::bag
