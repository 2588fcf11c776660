// The whole recording's counts per cell: hits where returns are, passes
// where beams crossed, each at most once per scan.

#include "tools/train/recording_map.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace legd::train {
namespace {

// A laser at the origin with `beams` beams over a full turn, every return at
// `range_m`.
LaserScan Ring(int beams, float range_m) {
  LaserScan s;
  s.angle_min_rad = -M_PI;
  s.angle_increment_rad = 2 * M_PI / beams;
  s.range_min_m = 0.05;
  s.range_max_m = 30;
  s.ranges_m.assign(beams, range_m);
  return s;
}

TEST(RecordingMapTest, CountsHitsAtReturnsAndPassesOnTheWay) {
  RecordingMap map(0.05, 8);
  const LaserScan scan = Ring(720, 2.02);
  for (int i = 0; i < 3; ++i) map.Add(scan, Rigid2{});
  EXPECT_EQ(map.scans(), 3);
  // The beams at 0° and 0.5° land in the cell at (2.0-2.05, 0-0.05): one
  // hit per scan however many returns it holds.
  const auto wall = map.At(2.01, 0.01);
  EXPECT_EQ(wall.hits, 3u);
  EXPECT_EQ(wall.passes, 0u);
  // Half way out, beams crossed it in every scan, once per scan.
  const auto inside = map.At(1.0 + 1e-3, 1e-3);
  EXPECT_EQ(inside.hits, 0u);
  EXPECT_EQ(inside.passes, 3u);
  // Beyond the returns nothing was seen.
  const auto behind = map.At(2.5, 0.01);
  EXPECT_EQ(behind.hits + behind.passes, 0u);
}

TEST(RecordingMapTest, AMovedObjectLeavesPassesWhereItStood) {
  RecordingMap map(0.05, 8);
  map.Add(Ring(720, 1.02), Rigid2{});  // something at 1 m all round
  map.Add(Ring(720, 3.0), Rigid2{});   // gone: beams pass where it stood
  const auto cell = map.At(1.01, 0.01);
  EXPECT_EQ(cell.hits, 1u);
  EXPECT_EQ(cell.passes, 1u);
}

TEST(RecordingMapTest, ThePoseTakesTheScanIntoTheFixedFrame) {
  RecordingMap map(0.05, 8);
  // The laser 10 m along x and turned by 90°: its beams ahead land near (10, 2.02).
  map.Add(Ring(720, 2.02), Rigid2{10, 0, M_PI / 2});
  EXPECT_EQ(map.At(10.01, 2.01).hits, 1u);
  EXPECT_EQ(map.At(10.01, 1.0).passes, 1u);
}

TEST(RecordingMapTest, NegativeCoordinatesAndTileEdgesAreCellsLikeAnyOther) {
  RecordingMap map(0.05, 8);
  // At (-5, -5) looking along -x: the returns land near (-7.02, -5), and the
  // beams cross x = -6.4, a tile edge (32 cells of 5 cm), on the way.
  map.Add(Ring(720, 2.02), Rigid2{-5, -5, M_PI});
  EXPECT_EQ(map.At(-7.01, -4.99).hits, 1u);
  EXPECT_EQ(map.At(-7.01, -4.99).passes, 0u);
  for (double x : {-5.5, -6.35, -6.45, -6.9}) EXPECT_EQ(map.At(x, -4.99).passes, 1u) << x;
  EXPECT_EQ(map.At(-7.5, -4.99).hits + map.At(-7.5, -4.99).passes, 0u) << "behind the returns";
}

TEST(RecordingMapTest, NoEchoIsFreeToTheReachAndLostPointsAreNothing) {
  RecordingMap map(0.1, 4);
  // 10° apart, so a beam's cells are its own.
  LaserScan scan = Ring(36, std::numeric_limits<float>::infinity());
  scan.ranges_m[18] = std::numeric_limits<float>::quiet_NaN();  // the +x beam lost
  map.Add(scan, Rigid2{});
  // The +y beam (x within rounding of 0, so either side of the cell edge).
  const auto along = [&](double y) { return map.At(0.05, y).passes + map.At(-0.05, y).passes; };
  EXPECT_EQ(along(3.0), 1u);  // no echo: free as far as the reach
  EXPECT_EQ(along(5.0), 0u);  // beyond it
  EXPECT_EQ(map.At(2.0, 0.05).passes + map.At(2.0, -0.05).passes,
            0u);  // along the lost beam: unknown
  EXPECT_EQ(map.At(0.05, 3.0).hits + map.At(-0.05, 3.0).hits, 0u);
  // A laser that sees 2 m at most says nothing of what lies beyond.
  RecordingMap short_sighted(0.1, 4);
  LaserScan near = Ring(36, std::numeric_limits<float>::infinity());
  near.range_max_m = 2;
  short_sighted.Add(near, Rigid2{});
  const auto seen = [&](double y) {
    return short_sighted.At(0.05, y).passes + short_sighted.At(-0.05, y).passes;
  };
  EXPECT_EQ(seen(1.5), 1u);
  EXPECT_EQ(seen(3.0), 0u);
}

}  // namespace
}  // namespace legd::train
