#include "client/frame_text.h"

#include "gmock/gmock.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"

namespace legd::client {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(FrameTextTest, TracksShowIdsPositionsAndOcclusion) {
  v1::TrackFrame f;
  f.set_sequence(12);
  f.set_scan_sequence(11);
  f.set_frame_id("odom");
  auto* t = f.add_tracks();
  t->set_id(4);
  t->set_x_m(1.5);
  t->set_y_m(-0.25);
  t->set_vx_mps(0.3);
  t->set_vy_mps(0.4);
  auto* o = f.add_tracks();
  o->set_id(9);
  o->set_state(v1::TRACK_STATE_OCCLUDED);
  const std::string line = FormatFrame(f);
  EXPECT_THAT(line, HasSubstr("#12 scan 11"));
  EXPECT_THAT(line, HasSubstr("[odom]"));
  EXPECT_THAT(line, HasSubstr("2 people"));
  EXPECT_THAT(line, HasSubstr("4(1.50,-0.25 v=0.50)"));
  EXPECT_THAT(line, HasSubstr("9?("));
  EXPECT_THAT(line, Not(HasSubstr("\n")));
}

TEST(FrameTextTest, SetpointAndLockNameTheirReasonAndState) {
  v1::VelocitySetpoint s;
  s.set_linear_mps(0.5);
  s.set_limit_reason(v1::LIMIT_REASON_EMERGENCY_STOP);
  EXPECT_THAT(FormatFrame(s), HasSubstr("v +0.50 m/s"));
  EXPECT_THAT(FormatFrame(s), HasSubstr("(EMERGENCY_STOP)"));
  v1::TargetLock l;
  l.set_state(v1::LOCK_STATE_LOCKED);
  l.set_track_id(3);
  l.set_range_m(1.2);
  l.mutable_last_event()->set_kind(v1::LOCK_EVENT_KIND_REACQUIRED);
  l.mutable_last_event()->set_number(5);
  l.set_emergency_stop(true);
  const std::string line = FormatFrame(l);
  EXPECT_THAT(line, HasSubstr("LOCKED track 3 at 1.20 m"));
  EXPECT_THAT(line, HasSubstr("event 5 REACQUIRED"));
  EXPECT_THAT(line, HasSubstr("E-STOP"));
}

TEST(FrameTextTest, ScanLineCountsReturnsAndIgnoresNaN) {
  v1::Scan s;
  s.set_angle_min_rad(-1);
  s.set_angle_increment_rad(0.5);
  for (float r : {2.0f, std::nanf(""), 0.75f, std::nanf("")}) s.add_ranges_m(r);
  const std::string line = FormatFrame(s);
  EXPECT_THAT(line, HasSubstr("4 beams (2 returns)"));
  EXPECT_THAT(line, HasSubstr("-1.00..0.50 rad"));
  EXPECT_THAT(line, HasSubstr("nearest 0.75 m"));
}

TEST(FrameTextTest, JsonIsOneParseableLineWithProtoFieldNames) {
  v1::LegClusterFrame f;
  f.set_sequence(7);
  auto* c = f.add_clusters();
  c->set_is_leg(true);
  c->set_girth_m(0.2);
  const std::string json = FrameJson(f);
  EXPECT_THAT(json, Not(HasSubstr("\n")));
  EXPECT_THAT(json, HasSubstr("\"girth_m\":0.2"));
  EXPECT_THAT(json, HasSubstr("\"density_weight\":0"));  // every field printed
  v1::LegClusterFrame back;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json, &back).ok());
  EXPECT_EQ(back.sequence(), 7u);
  EXPECT_TRUE(back.clusters(0).is_leg());
}

}  // namespace
}  // namespace legd::client
