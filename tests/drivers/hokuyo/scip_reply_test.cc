// PP/VV decoding and MD/ME scan replies into LaserScans: angles from
// AFRT/ARES, ranges in metres, invalid values NaN, ME intensities, values
// straddling the 64-character blocks (§C3, §C7, §C8, §C11.5).

#include "drivers/hokuyo/scip_reply.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

// A real UTM-30LX-EW's PP values (device-protocols.md §C9, [H9]).
ScipReply UtmPp() {
  return {"PP",
          "00",
          {"MODL:UTM-30LX-EW;", "DMIN:23;", "DMAX:60000;", "ARES:1440;", "AMIN:0;", "AMAX:1080;",
           "AFRT:540;", "SCAN:2400;"}};
}

ScipReply ScanReply(const ScanCommand& c, uint32_t ts, const std::vector<uint32_t>& d,
                    const std::vector<uint32_t>& e = {}, int remaining = 0) {
  std::string payload;
  for (size_t j = 0; j < d.size(); ++j) {
    payload += EncodeScipValue(d[j], 3);
    if (c.intensities) payload += EncodeScipValue(e[j], 3);
  }
  ScipReply r{c.EchoPrefix() + (remaining < 10 ? "0" : "") + std::to_string(remaining),
              "99",
              {EncodeScipValue(ts, 4)}};
  for (std::string& b : SplitScipPayload(payload)) r.lines.push_back(std::move(b));
  return r;
}

TEST(ScipReplyTest, PpGivesTheGeometry) {
  auto p = ParseSensorParameters(UtmPp());
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->model, "UTM-30LX-EW");
  EXPECT_EQ(p->dmin_mm, 23);
  EXPECT_EQ(p->dmax_mm, 60000);
  EXPECT_EQ(p->ares, 1440);
  EXPECT_NEAR(p->StepAngleRad(0), -135 * M_PI / 180, 1e-12);
  EXPECT_NEAR(p->StepAngleRad(540), 0, 1e-12);
  EXPECT_NEAR(p->StepAngleRad(1080), 135 * M_PI / 180, 1e-12);
  EXPECT_NEAR(p->scan_period_s(), 0.025, 1e-12);
  EXPECT_NEAR(p->step_time_s(), 17.36e-6, 1e-8);
}

TEST(ScipReplyTest, PpErrorsNameTheKey) {
  ScipReply r = UtmPp();
  r.lines.erase(r.lines.begin() + 3);  // ARES
  EXPECT_NE(ParseSensorParameters(r).status().message().find("ARES"), std::string::npos);
  r = UtmPp();
  r.lines[1] = "DMIN:x;";
  EXPECT_NE(ParseSensorParameters(r).status().message().find("DMIN"), std::string::npos);
  r = UtmPp();
  r.lines[2] = "DMAX:10;";
  EXPECT_FALSE(ParseSensorParameters(r).ok());
  r = UtmPp();
  r.lines[4] = "AMIN";
  EXPECT_EQ(ParseSensorParameters(r).status().code(), absl::StatusCode::kDataLoss);
  r = UtmPp();
  r.status = "0E";
  EXPECT_EQ(ParseSensorParameters(r).status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(ScipReplyTest, VvByKey) {
  auto v = ParseVersionInfo({"VV",
                             "00",
                             {"SERI:H1234567;", "VEND:Hokuyo Automatic Co., Ltd.;",
                              "PROD:UST-10LX;", "FIRM:4.0.2-A;", "PROT:SCIP 2.2;"}});
  ASSERT_TRUE(v.ok()) << v.status();
  EXPECT_EQ(v->product, "UST-10LX");
  EXPECT_EQ(v->Describe(),
            "Hokuyo Automatic Co., Ltd. UST-10LX serial H1234567 fw 4.0.2-A, SCIP 2.2");
}

TEST(ScipReplyTest, AFullMdScanStraddlesBlocksAndMapsToMetres) {
  const SensorParameters p = *ParseSensorParameters(UtmPp());
  ScanCommand c;  // MD 0..1080, 1081 values = 3243 characters = 50 blocks + 43
  std::vector<uint32_t> d(1081);
  for (size_t j = 0; j < d.size(); ++j) d[j] = static_cast<uint32_t>(1000 + j);
  d[10] = 1;      // an error code below DMIN
  d[20] = 65533;  // a UST "nothing there" value above DMAX (◐)
  d[30] = 23;     // DMIN itself is valid
  const ScipReply r = ScanReply(c, 123456, d);
  ASSERT_EQ(r.lines.size(), 1u + 51u);
  EXPECT_EQ(r.lines.back().size(), 43u);
  auto raw = DecodeScanReply(r, c);
  ASSERT_TRUE(raw.ok()) << raw.status();
  EXPECT_EQ(raw->timestamp_ms, 123456u);
  EXPECT_EQ(raw->distance_mm, d);
  const absl::Time t0 = absl::FromUnixSeconds(1000);
  const LaserScan s = ToLaserScan(*raw, p, c, t0);
  ASSERT_EQ(s.ranges_m.size(), 1081u);
  EXPECT_NEAR(s.angle_min_rad, -0.75 * M_PI, 1e-12);
  EXPECT_NEAR(s.angle_increment_rad, 2 * M_PI / 1440, 1e-12);
  EXPECT_NEAR(s.BeamAngle(540), 0, 1e-9);
  EXPECT_FLOAT_EQ(s.ranges_m[0], 1.0f);
  EXPECT_FLOAT_EQ(s.ranges_m[540], 1.540f);
  EXPECT_TRUE(std::isnan(s.ranges_m[10]));
  EXPECT_TRUE(std::isnan(s.ranges_m[20]));
  const LaserScan free = ToLaserScan(*raw, p, c, t0, /*above_dmax_is_free=*/true);
  EXPECT_TRUE(std::isnan(free.ranges_m[10])) << "an error code stays unknown";
  EXPECT_EQ(free.ranges_m[20], std::numeric_limits<float>::infinity());
  EXPECT_FALSE(free.IsValidRange(free.ranges_m[20]));
  EXPECT_FLOAT_EQ(s.ranges_m[30], 0.023f);
  EXPECT_DOUBLE_EQ(s.range_min_m, 0.023);
  EXPECT_DOUBLE_EQ(s.range_max_m, 60.0);
  EXPECT_TRUE(s.intensities.empty());
  EXPECT_EQ(s.acquisition_time, t0);
  EXPECT_NEAR(s.beam_time_offset_s[1080], 1080 * 60.0 / (2400 * 1440), 1e-9);
}

TEST(ScipReplyTest, MeCarriesIntensitiesAndAClusterWidensTheBeams) {
  const SensorParameters p = *ParseSensorParameters(UtmPp());
  ScanCommand c;
  c.intensities = true;
  c.start_step = 100;
  c.end_step = 200;
  c.cluster = 3;  // ⌈101 / 3⌉ = 34 values
  ASSERT_EQ(c.values(), 34u);
  std::vector<uint32_t> d(34, 2500), e(34);
  for (size_t j = 0; j < e.size(); ++j) e[j] = static_cast<uint32_t>(5000 + j);
  auto raw = DecodeScanReply(ScanReply(c, 7, d, e, 41), c);
  ASSERT_TRUE(raw.ok()) << raw.status();
  EXPECT_EQ(raw->remaining, 41);
  const absl::Time t0 = absl::FromUnixSeconds(1000);
  const LaserScan s = ToLaserScan(*raw, p, c, t0);
  ASSERT_EQ(s.intensities.size(), 34u);
  EXPECT_FLOAT_EQ(s.intensities[33], 5033.0f);
  EXPECT_NEAR(s.angle_min_rad, (100 - 540) * 2 * M_PI / 1440, 1e-12);
  EXPECT_NEAR(s.angle_increment_rad, 3 * 2 * M_PI / 1440, 1e-12);
  EXPECT_NEAR(absl::ToDoubleSeconds(s.acquisition_time - t0), 100 * p.step_time_s(), 1e-9);
  EXPECT_NEAR(s.beam_time_offset_s[1], 3 * p.step_time_s(), 1e-9);
}

TEST(ScipReplyTest, ScanRepliesThatDoNotFitTheCommandAreRefused) {
  ScanCommand c;
  const std::vector<uint32_t> d(1081, 1000);
  ScipReply r = ScanReply(c, 0, d);
  r.lines.pop_back();  // a block short
  EXPECT_NE(DecodeScanReply(r, c).status().message().find("characters"), std::string::npos);
  r = ScanReply(c, 0, d);
  r.echo = "MD0000107000000";
  EXPECT_NE(DecodeScanReply(r, c).status().message().find("echo"), std::string::npos);
  r = ScanReply(c, 0, d);
  r.status = "50";
  EXPECT_EQ(DecodeScanReply(r, c).status().code(), absl::StatusCode::kFailedPrecondition);
  r = ScanReply(c, 0, d);
  r.lines[0] = "00";
  EXPECT_NE(DecodeScanReply(r, c).status().message().find("timestamp"), std::string::npos);
  ScanCommand me = c;
  me.intensities = true;
  EXPECT_FALSE(DecodeScanReply(ScanReply(c, 0, d), me).ok()) << "an MD reply is not an ME one";
}

}  // namespace
}  // namespace legd::hokuyo
