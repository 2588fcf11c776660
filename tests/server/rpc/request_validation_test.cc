#include "server/rpc/request_validation.h"

#include <cmath>
#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/status_details.h"

namespace legd::rpc {
namespace {

using ::testing::HasSubstr;

TEST(RequestValidationTest, MaxRateIsAFiniteNonNegativeBoundedNumber) {
  EXPECT_TRUE(CheckMaxRate(0).ok());
  EXPECT_TRUE(CheckMaxRate(20).ok());
  EXPECT_TRUE(CheckMaxRate(kMaxRateHz).ok());
  for (double bad : {-1.0, kMaxRateHz + 1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const absl::Status s = CheckMaxRate(bad);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_THAT(s.message(), HasSubstr("max_rate_hz"));
    // Clients read the field from the BadRequest, not the message.
    ASSERT_EQ(FieldViolationsOf(s).size(), 1u);
    EXPECT_EQ(FieldViolationsOf(s)[0].first, "max_rate_hz");
    EXPECT_EQ(ReasonOf(s), "INVALID_FIELD");
  }
}

TEST(RequestValidationTest, FrameMustBeAKnownValue) {
  EXPECT_TRUE(CheckFrame(v1::FRAME_UNSPECIFIED).ok());
  EXPECT_TRUE(CheckFrame(v1::FRAME_ODOM).ok());
  const absl::Status s = CheckFrame(17);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("frame"));
  ASSERT_EQ(FieldViolationsOf(s).size(), 1u);
  EXPECT_EQ(FieldViolationsOf(s)[0].first, "frame");
}

TEST(RequestValidationTest, LockTargetNeedsANonZeroIdOrNearest) {
  v1::LockTargetRequest r;
  EXPECT_THAT(CheckLockTarget(r).message(), HasSubstr("track_id or nearest"));
  r.set_track_id(0);
  EXPECT_THAT(CheckLockTarget(r).message(), HasSubstr("track_id"));
  r.set_track_id(7);
  EXPECT_TRUE(CheckLockTarget(r).ok());
  r.set_nearest(false);
  EXPECT_EQ(CheckLockTarget(r).code(), absl::StatusCode::kInvalidArgument);
  r.set_nearest(true);
  EXPECT_TRUE(CheckLockTarget(r).ok());
}

TEST(RequestValidationTest, AModelPathIsBoundedAndPrintable) {
  EXPECT_TRUE(CheckModelPath("").ok());
  EXPECT_TRUE(CheckModelPath("/var/lib/legd/site model.legmodel").ok());
  EXPECT_TRUE(CheckModelPath(std::string(kMaxPathBytes, 'a')).ok());
  EXPECT_EQ(CheckModelPath(std::string(kMaxPathBytes + 1, 'a')).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(CheckModelPath(std::string("a\0b", 3)).ok());
  EXPECT_FALSE(CheckModelPath("a\x7f").ok());
  EXPECT_FALSE(CheckModelPath("a\nb").ok());
}

TEST(RequestValidationTest, GetTracksRangeIsAFiniteBoundedNumber) {
  v1::GetTracksRequest r;
  EXPECT_TRUE(CheckGetTracks(r).ok());
  r.set_max_range_m(kMaxTrackRangeM);
  EXPECT_TRUE(CheckGetTracks(r).ok());
  for (double bad :
       {-0.1, kMaxTrackRangeM + 1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    r.set_max_range_m(bad);
    const absl::Status s = CheckGetTracks(r);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(s.message().find("max_range_m"), std::string::npos) << s;
  }
  r.set_max_range_m(1);
  r.set_frame(static_cast<v1::CoordinateFrame>(42));
  EXPECT_FALSE(CheckGetTracks(r).ok());
}

TEST(RequestValidationTest, ATracksRegionIsAnOrderedBoundedBox) {
  v1::GetTracksRequest r;
  auto* box = r.mutable_region();
  box->set_x_min_m(0);
  box->set_x_max_m(3);
  box->set_y_min_m(-1);
  box->set_y_max_m(1);
  EXPECT_TRUE(CheckGetTracks(r).ok());
  const auto violation = [&] {
    const auto v = FieldViolationsOf(CheckGetTracks(r));
    return v.size() == 1 ? v[0].first : std::string("(none)");
  };
  box->set_x_max_m(0);
  EXPECT_EQ(violation(), "region.x_max_m") << "an empty box asks for nobody";
  box->set_x_max_m(3);
  box->set_y_min_m(2);
  EXPECT_EQ(violation(), "region.y_max_m");
  box->set_y_min_m(-1);
  box->set_x_min_m(std::nan(""));
  EXPECT_EQ(violation(), "region.x_min_m");
  box->set_x_min_m(0);
  box->set_y_max_m(kMaxTrackRangeM + 1);
  EXPECT_EQ(violation(), "region.y_max_m");
  box->set_y_max_m(-std::numeric_limits<double>::infinity());
  EXPECT_EQ(violation(), "region.y_max_m");
  // Thinner than a centimetre, the box the filter compares would be a line.
  box->set_y_max_m(1);
  box->set_x_min_m(0.001);
  box->set_x_max_m(0.004);
  EXPECT_EQ(violation(), "region.x_max_m");
  box->set_x_max_m(0.011);
  EXPECT_TRUE(CheckGetTracks(r).ok());
  // Present but left at zero is an empty box, not "everywhere".
  r.mutable_region()->Clear();
  EXPECT_EQ(CheckGetTracks(r).code(), absl::StatusCode::kInvalidArgument);
  r.clear_region();
  EXPECT_TRUE(CheckGetTracks(r).ok());
}

TEST(RequestValidationTest, EmergencyStopReasonIsBounded) {
  v1::EmergencyStopRequest r;
  EXPECT_TRUE(CheckEmergencyStop(r).ok());
  r.set_reason(std::string(kMaxReasonBytes, 'x'));
  EXPECT_TRUE(CheckEmergencyStop(r).ok());
  r.set_reason(std::string(kMaxReasonBytes + 1, 'x'));
  EXPECT_THAT(CheckEmergencyStop(r).message(), HasSubstr("reason"));
}

}  // namespace
}  // namespace legd::rpc
