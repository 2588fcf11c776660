// What the emulator renders from a scene: steps mapped onto the scene's
// beams, the no-echo and too-near codes, and a cluster's smallest valid
// value (§C3, §C8).

#include "drivers/hokuyo/emulator/scan_reply_renderer.h"

#include <cmath>

#include "drivers/hokuyo/emulator/hokuyo_emulator.h"
#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

// Beam i (of the full circle from −180°) at 1 + i/1000 m, with exceptions.
class RampScene final : public r2000::ScanSceneInterface {
 public:
  void Render(double, uint16_t, int samples, std::vector<float>* ranges,
              std::vector<float>* amplitudes) override {
    ranges->resize(static_cast<size_t>(samples));
    amplitudes->assign(static_cast<size_t>(samples), 500.0f);
    for (int i = 0; i < samples; ++i)
      (*ranges)[static_cast<size_t>(i)] = 1.0f + static_cast<float>(i) / 1000.0f;
    (*ranges)[720] = std::nanf("");  // straight ahead: no echo
    (*ranges)[721] = 0.005f;         // nearer than DMIN
    (*ranges)[722] = 40.0f;          // beyond DMAX (30 m)
  }
};

TEST(ScanReplyRendererTest, StepsLookAtTheirBeamsAndOutOfRangeGetsItsCodes) {
  RampScene scene;
  const SensorParameters p = ModelParameters(HokuyoModel::kUst10lx);
  ScanCommand c;
  const RenderedScan r = RenderScan(&scene, 0, 0, p, c);
  ASSERT_EQ(r.distance_mm.size(), 1081u);
  EXPECT_EQ(r.distance_mm[0], 1180u);  // step 0 at −135°: beam 180
  EXPECT_EQ(r.distance_mm[540], kNoEchoMm);
  EXPECT_EQ(r.distance_mm[541], 1u);
  EXPECT_EQ(r.distance_mm[542], kNoEchoMm);
  EXPECT_EQ(r.distance_mm[1080], 2260u);  // +135°: beam 1260
  EXPECT_TRUE(r.intensity.empty());
}

TEST(ScanReplyRendererTest, AClusterReportsItsSmallestValidValue) {
  RampScene scene;
  const SensorParameters p = ModelParameters(HokuyoModel::kUst10lx);
  ScanCommand c;
  c.intensities = true;
  c.start_step = 538;
  c.end_step = 543;
  c.cluster = 3;  // {538, 539, 540} and {541, 542, 543}
  const RenderedScan r = RenderScan(&scene, 0, 0, p, c);
  ASSERT_EQ(r.distance_mm.size(), 2u);
  EXPECT_EQ(r.distance_mm[0],
            1718u);  // 538 → beam 718; 540's no-echo code is not the smallest valid
  EXPECT_EQ(r.distance_mm[1], 1723u);  // only 543 is valid
  EXPECT_EQ(r.intensity, (std::vector<uint32_t>{500, 500}));
}

TEST(ScanReplyRendererTest, AnErrorReplyCarriesNoData) {
  ScanCommand c;
  const ScipReply r = MakeScanReply(c, "t", 3, 25, std::vector<uint32_t>(1081, 1000), {}, "50");
  EXPECT_EQ(r.echo,
            "MD00001080010"
            "03;t");
  EXPECT_EQ(r.status, "50");
  EXPECT_TRUE(r.lines.empty());
}

}  // namespace
}  // namespace legd::hokuyo
