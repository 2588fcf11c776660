#include "client/mount_check.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd::client {
namespace {

v1::LegClusterFrame FrameWith(std::vector<std::pair<double, double>> centroids) {
  v1::LegClusterFrame f;
  f.set_frame_id("base_link");
  for (const auto& [x, y] : centroids) {
    auto* c = f.add_clusters();
    c->set_x_m(x);
    c->set_y_m(y);
  }
  return f;
}

TEST(MountCheckTest, AYawErrorShowsAsTheSameBearingErrorAndAnOffsetAsItself) {
  // A mount yawed 2 degrees to the left of what the config says: the post
  // 2 m ahead is seen 2 degrees to the left of where it stands.
  const double yaw = 2 * M_PI / 180;
  auto check = MountCheck::Create(2.0, 0.0, 0.5);
  ASSERT_TRUE(check.ok()) << check.status();
  for (int i = 0; i < 9; ++i) {
    // Another cluster (a leg) nearby, and the post with a little noise.
    const double noise = 0.002 * ((i % 3) - 1);
    check->Add(FrameWith({{1.4, 0.3}, {2.0 * std::cos(yaw) + noise, 2.0 * std::sin(yaw)}}));
  }
  auto r = check->Finish();
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->scans, 9);
  EXPECT_EQ(r->seen, 9);
  EXPECT_NEAR(r->bearing_error_rad, yaw, 1e-9);
  EXPECT_NEAR(r->range_error_m, 0.0, 1e-9);
  EXPECT_NEAR(r->error_y_m, 2.0 * std::sin(yaw), 1e-9);
  // Shifted 5 cm back: the post seen 5 cm farther, no bearing error.
  auto shifted = MountCheck::Create(2.0, 0.0, 0.5);
  shifted->Add(FrameWith({{2.05, 0.0}}));
  auto s = shifted->Finish();
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->error_x_m, 0.05, 1e-12);
  EXPECT_NEAR(s->range_error_m, 0.05, 1e-12);
  EXPECT_NEAR(s->bearing_error_rad, 0.0, 1e-12);
}

TEST(MountCheckTest, TheMedianOverScansIgnoresAFewWrongOnesAndScansWithoutThePost) {
  auto check = MountCheck::Create(0.0, -3.0, 0.5);  // 3 m to the right
  ASSERT_TRUE(check.ok());
  for (int i = 0; i < 7; ++i) check->Add(FrameWith({{0.01, -3.02}}));
  check->Add(FrameWith({{0.4, -2.8}}));  // someone's leg beside it, nearer to nothing better
  check->Add(FrameWith({}));             // the post occluded
  check->Add(FrameWith({{3.0, 0.0}}));   // outside the radius: not counted
  auto r = check->Finish();
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->scans, 10);
  EXPECT_EQ(r->seen, 8);
  EXPECT_DOUBLE_EQ(r->seen_x_m, 0.01);
  EXPECT_DOUBLE_EQ(r->seen_y_m, -3.02);
  // Bearing from the base's origin: a little counter-clockwise of -90 deg.
  EXPECT_NEAR(r->bearing_error_rad, std::atan2(-3.02, 0.01) + M_PI / 2, 1e-12);
  const std::string text = MountCheck::Describe(*r, 0.0, -3.0);
  EXPECT_NE(text.find("median of 8 of 10 scans"), std::string::npos) << text;
  EXPECT_EQ(MountCheck::Json(*r, 0.0, -3.0)["seen"], 8);
}

TEST(MountCheckTest, TheNearestClusterWithinTheRadiusCounts) {
  auto check = MountCheck::Create(2.0, 0.0, 0.3);
  ASSERT_TRUE(check.ok());
  check->Add(FrameWith({{2.25, 0.0}, {2.02, 0.01}, {1.9, 0.2}}));
  auto r = check->Finish();
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r->seen_x_m, 2.02);
}

TEST(MountCheckTest, NothingNearThePlaceIsNotFoundSayingWhere) {
  auto check = MountCheck::Create(2.0, 0.0, 0.5);
  ASSERT_TRUE(check.ok());
  check->Add(FrameWith({{4.0, 1.0}}));
  auto r = check->Finish();
  ASSERT_EQ(r.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("(2.00, 0.00)"), std::string::npos) << r.status();
}

TEST(MountCheckTest, BadPlacesAndRadiiAreRefused) {
  EXPECT_EQ(MountCheck::Create(0.1, 0.1, 0.5).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MountCheck::Create(2, 0, 0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MountCheck::Create(2, 0, NAN).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MountCheck::Create(INFINITY, 0, 0.5).status().code(),
            absl::StatusCode::kInvalidArgument);
  auto place = ParsePlace("2.5,-0.25");
  ASSERT_TRUE(place.ok());
  EXPECT_DOUBLE_EQ(place->first, 2.5);
  EXPECT_DOUBLE_EQ(place->second, -0.25);
  for (const char* bad : {"2.5", "2.5,", "a,b", "1,2,3", "", "nan,0", "inf,1"}) {
    EXPECT_FALSE(ParsePlace(bad).ok()) << bad;
  }
}

}  // namespace
}  // namespace legd::client
