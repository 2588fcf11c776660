#include "server/perception/scan_segmenter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::perception {
namespace {

using testing::AddCircle;
using testing::EmptyScan;

// leg_tracker's ScanProcessor::splitConnected as written there: a beam-ordered
// list of unassigned points; each member of the growing cluster walks the
// list from its start up to beam + floor(asin(d / r) / increment) (no end when
// the distance reaches the sensor or the increment is not positive) and takes
// every point strictly within d. Quadratic, and the definition the fast
// segmenter must reproduce exactly.
std::vector<std::vector<int>> ReferenceClusters(const std::vector<ScanPoint>& points, double inc,
                                                double d) {
  std::vector<int> unassigned(points.size());
  for (size_t i = 0; i < points.size(); ++i) unassigned[i] = static_cast<int>(i);
  std::vector<std::vector<int>> clusters;
  while (!unassigned.empty()) {
    std::vector<int> queue = {unassigned.front()};
    unassigned.erase(unassigned.begin());
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const ScanPoint& q = points[queue[qi]];
      long limit = std::numeric_limits<long>::max();
      if (d < q.range && inc > 0) limit = q.beam + static_cast<long>(std::asin(d / q.range) / inc);
      for (auto it = unassigned.begin(); it != unassigned.end() && points[*it].beam < limit;) {
        if (std::hypot(points[*it].x - q.x, points[*it].y - q.y) < d) {
          queue.push_back(*it);
          it = unassigned.erase(it);
        } else {
          ++it;
        }
      }
    }
    std::sort(queue.begin(), queue.end());
    clusters.push_back(queue);
  }
  return clusters;
}

// The clusters as lists of beams, for comparison.
std::vector<std::vector<int>> Beams(const std::vector<PointCluster>& clusters) {
  std::vector<std::vector<int>> out;
  for (const auto& c : clusters) {
    out.emplace_back();
    for (const auto& p : c.points) out.back().push_back(p.beam);
  }
  return out;
}
std::vector<std::vector<int>> Beams(const std::vector<std::vector<int>>& indices,
                                    const std::vector<ScanPoint>& points) {
  std::vector<std::vector<int>> out;
  for (const auto& c : indices) {
    out.emplace_back();
    for (int i : c) out.back().push_back(points[i].beam);
  }
  return out;
}

v1::SegmentationConfig Defaults() {
  v1::SegmentationConfig c;
  MaterializeDefaults(&c);
  return c;
}

TEST(ScanSegmenterTest, EmptyAndAllInvalidScansGiveNoClusters) {
  LaserScan empty;
  EXPECT_TRUE(SegmentScan(empty, Defaults()).empty());
  LaserScan invalid = EmptyScan(360, -M_PI, 2 * M_PI / 360);
  invalid.ranges_m[0] = INFINITY;
  invalid.ranges_m[1] = -INFINITY;
  invalid.ranges_m[2] = 0.01f;  // below range_min
  invalid.ranges_m[3] = 30.0f;  // == range_max
  invalid.ranges_m[4] = 99.0f;
  EXPECT_TRUE(SegmentScan(invalid, Defaults()).empty());
  EXPECT_TRUE(ValidPoints(invalid).empty());
}

TEST(ScanSegmenterTest, TwoLegsApartAreTwoClustersWithTheirMeans) {
  LaserScan s = EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
  AddCircle(&s, 2.0, 0.15, 0.06);
  AddCircle(&s, 2.0, -0.15, 0.06);
  const auto clusters = SegmentScan(s, Defaults());
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_NEAR(clusters[0].mean_y, -0.15, 0.05);  // ordered by first beam (angle)
  EXPECT_NEAR(clusters[1].mean_y, 0.15, 0.05);
  for (const auto& c : clusters) {
    EXPECT_GE(c.points.size(), 3u);
    EXPECT_NEAR(c.mean_x, 2.0 - 0.06 * 0.7, 0.05);
  }
}

TEST(ScanSegmenterTest, EuclideanJoinsAcrossAnInvalidBeamJumpDistanceToo) {
  LaserScan s = EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
  AddCircle(&s, 1.0, 0.0, 0.08);
  s.ranges_m[720] = NAN;  // a dropped return in the middle of the leg
  auto c = SegmentScan(s, Defaults());
  EXPECT_EQ(c.size(), 1u);
  auto cfg = Defaults();
  cfg.set_method(v1::SEGMENTATION_METHOD_JUMP_DISTANCE);
  EXPECT_EQ(SegmentScan(s, cfg).size(), 1u);
}

TEST(ScanSegmenterTest, EuclideanReachesBackToEarlierBeamsJumpDistanceDoesNot) {
  // Beam order a(near) b(far, between) c(near, close to a): region growing
  // joins a and c, jump distance splits at b.
  std::vector<ScanPoint> pts = {{0, 1.0f, 1.0, 0.0}, {1, 3.0f, 3.0, 0.01}, {2, 1.0f, 1.0, 0.05}};
  const auto eu = EuclideanClusters(pts, 0.01, 0.13);
  ASSERT_EQ(eu.size(), 2u);
  EXPECT_EQ(eu[0].points.size(), 2u);
  const auto jd = JumpDistanceClusters(pts, 0.13);
  EXPECT_EQ(jd.size(), 3u);
}

TEST(ScanSegmenterTest, FiltersByPointCountAndDistance) {
  LaserScan s = EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
  AddCircle(&s, 0.0, 12.0, 0.2);  // beyond the 10 m default
  AddCircle(&s, 2.0, 0.0, 0.06);
  s.ranges_m[100] = 4.0f;  // a lone point
  auto c = SegmentScan(s, Defaults());
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].mean_x, 2.0, 0.1);
  EXPECT_NEAR(c[0].mean_y, 0.0, 0.1);
  auto cfg = Defaults();
  cfg.set_min_points(1);
  cfg.set_max_detection_distance_m(20);
  EXPECT_EQ(SegmentScan(s, cfg).size(), 3u);
}

TEST(ScanSegmenterTest, ClockwiseScansSegmentTheSame) {
  LaserScan ccw = EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
  AddCircle(&ccw, 2.0, 0.3, 0.06);
  AddCircle(&ccw, 1.5, -0.4, 0.06);
  LaserScan cw = EmptyScan(1440, M_PI, -2 * M_PI / 1440);
  AddCircle(&cw, 2.0, 0.3, 0.06);
  AddCircle(&cw, 1.5, -0.4, 0.06);
  EXPECT_EQ(SegmentScan(ccw, Defaults()).size(), 2u);
  EXPECT_EQ(SegmentScan(cw, Defaults()).size(), 2u);
}

TEST(ScanSegmenterTest, NearTheSensorTheWindowCoversEverything) {
  // Points closer than the threshold: asin would be undefined; must not crash.
  std::vector<ScanPoint> pts = {{0, 0.1f, 0.1, 0.0}, {500, 0.08f, 0.02, 0.08}};
  EXPECT_EQ(EuclideanClusters(pts, 0.001, 0.13).size(), 1u);
}

TEST(ScanSegmenterTest, EuclideanClustersAreLegTrackersOnRandomScenes) {
  // Cluttered scenes at many resolutions and fields of view, both turning
  // directions, with dropouts, returns near the sensor (where the window is
  // everything) and objects straddling the seam of a full turn, where a
  // shortcut that looked only near a point's own beam would split clusters.
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(0, 1);
  const double kFov[] = {2 * M_PI, 2 * M_PI, 1.5 * M_PI, M_PI / 3};
  const int kBeams[] = {90, 360, 768, 1440, 3600};
  int scenes = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const double fov = kFov[trial % 4];
    const int n = kBeams[(trial / 4) % 5];
    const bool clockwise = trial % 7 == 3;
    const double inc = (clockwise ? -fov : fov) / n;
    const double start = clockwise ? M_PI - 1e-9 : -M_PI;
    LaserScan s = EmptyScan(n, start, inc, static_cast<float>(3 + 4 * u(rng)));
    for (int k = 0; k < 25; ++k) {
      const double a = 2 * M_PI * u(rng), r = 0.1 + 5 * u(rng);
      AddCircle(&s, r * std::cos(a), r * std::sin(a), 0.01 + 0.2 * u(rng));
    }
    // An object on the seam (angle ±pi), straddling first and last beam.
    AddCircle(&s, -1.0 - u(rng), 0.0, 0.05 + 0.1 * u(rng));
    for (auto& r : s.ranges_m) {
      if (u(rng) < 0.03) r = NAN;
      if (u(rng) < 0.01) r = static_cast<float>(0.06 + 0.1 * u(rng));  // inside the window's reach
      if (std::isfinite(r)) r += static_cast<float>(0.01 * (u(rng) - 0.5));
    }
    const auto points = ValidPoints(s);
    for (double d : {0.05, 0.13, 0.4}) {
      ASSERT_EQ(Beams(EuclideanClusters(points, inc, d)),
                Beams(ReferenceClusters(points, inc, d), points))
          << "trial " << trial << " beams " << n << " fov " << fov << " d " << d;
      ++scenes;
    }
  }
  EXPECT_EQ(scenes, 360);
}

TEST(ScanSegmenterTest, APointReachedOnlyOneWayJoinsTheClusterThatReachesIt) {
  // a (beam 10, 1 m) and b (beam 23, 0.99 m) lie 0.1296 m apart, within
  // 0.13 m, but b is exactly a's window (floor(asin(0.13) / 0.01) = 13 beams)
  // ahead, so b reaches a and a does not reach b. b belongs to a cluster that
  // starts before a (at beam 0: beams 0-22 at 0.3 m, b, and a ramp from b
  // back to 0.3 m at beams 24-40), so that cluster takes a too, as
  // leg_tracker's growth does; counting only mutual neighbours would leave a
  // alone.
  LaserScan s = EmptyScan(61, 0.0, 0.01);
  for (int i = 0; i <= 22; ++i) s.ranges_m[i] = 0.3f;
  s.ranges_m[10] = 1.0f;      // a
  s.ranges_m[23] = 0.99156f;  // b
  for (int i = 24; i <= 40; ++i) s.ranges_m[i] = static_cast<float>(0.99 - (i - 24) * (0.69 / 16));
  const auto points = ValidPoints(s);
  const auto clusters = EuclideanClusters(points, s.angle_increment_rad, 0.13);
  EXPECT_EQ(Beams(clusters), Beams(ReferenceClusters(points, s.angle_increment_rad, 0.13), points));
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].points.size(), 41u);
}

TEST(ScanSegmenterTest, ALongSegmentThatStartsNearAnotherAndEndsAtTheSeamReachesItAcrossTheSeam) {
  // Counter-clockwise, 1 degree a beam: a (beams 0-2, 1 m), s (3-5, 1.5 m),
  // a gap, and t (7-359) a ramp from 1 m back to 1.5 m. t starts within
  // reach of s but matches it only at its far end, across the seam: beam
  // 359 reaches beam 3 (4 degrees at 1.5 m, 0.105 m). One cluster in
  // leg_tracker; a shortcut that compared s and t only near their nearer
  // ends made two.
  LaserScan ccw = EmptyScan(360, -M_PI, 2 * M_PI / 360);
  for (int i = 0; i <= 2; ++i) ccw.ranges_m[i] = 1.0f;
  for (int i = 3; i <= 5; ++i) ccw.ranges_m[i] = 1.5f;
  for (int i = 7; i < 360; ++i) ccw.ranges_m[i] = static_cast<float>(1.0 + 0.5 * (i - 7) / 352.0);
  // Clockwise (no beam limit): beams 0-2 at 1.5 m, then a ramp 1 -> 1.5 m
  // from beam 4 to the seam, whose last beam is 1 degree from beam 0.
  LaserScan cw = EmptyScan(360, M_PI - 1e-9, -2 * M_PI / 360);
  for (int i = 0; i <= 2; ++i) cw.ranges_m[i] = 1.5f;
  for (int i = 4; i < 360; ++i) cw.ranges_m[i] = static_cast<float>(1.0 + 0.5 * (i - 4) / 355.0);
  for (const LaserScan* s : {&ccw, &cw}) {
    const auto points = ValidPoints(*s);
    const auto clusters = EuclideanClusters(points, s->angle_increment_rad, 0.13);
    EXPECT_EQ(Beams(clusters),
              Beams(ReferenceClusters(points, s->angle_increment_rad, 0.13), points));
    EXPECT_EQ(clusters.size(), 1u);
  }
}

TEST(ScanSegmenterTest, AScanWithBothEndsOfTheTurnIsSegmentedAsLegTrackerDoes) {
  // 361 beams at 1 degree: the last beam points where the first does.
  LaserScan s = EmptyScan(361, -M_PI, 2 * M_PI / 360);
  AddCircle(&s, -1.5, 0.0, 0.08);  // on the seam: the first and the last beams
  AddCircle(&s, 1.0, 0.5, 0.06);
  const auto points = ValidPoints(s);
  EXPECT_EQ(Beams(EuclideanClusters(points, s.angle_increment_rad, 0.13)),
            Beams(ReferenceClusters(points, s.angle_increment_rad, 0.13), points));
}

TEST(ScanSegmenterTest, AnObjectOnTheSeamOfAFullTurnIsSplitAsLegTrackerSplitsIt) {
  // An object crossing angle pi: its points are the scan's first and last
  // beams. The first beams start a cluster whose walks end a window after
  // them, so they never reach the last beams, and by the time those grow
  // the first are taken: two clusters, in leg_tracker and here.
  LaserScan s = EmptyScan(3600, -M_PI, 2 * M_PI / 3600);
  AddCircle(&s, -1.5, 0.0, 0.08);
  const auto points = ValidPoints(s);
  ASSERT_GT(points.size(), 10u);
  ASSERT_EQ(points.front().beam, 0);
  ASSERT_EQ(points.back().beam, 3599);
  const auto clusters = EuclideanClusters(points, s.angle_increment_rad, 0.13);
  EXPECT_EQ(Beams(clusters), Beams(ReferenceClusters(points, s.angle_increment_rad, 0.13), points));
  EXPECT_EQ(clusters.size(), 2u);
}

}  // namespace
}  // namespace legd::perception
