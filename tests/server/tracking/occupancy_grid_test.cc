#include "server/tracking/occupancy_grid.h"

#include <cmath>
#include <limits>
#include <vector>

#include "gtest/gtest.h"

namespace legd::tracking {
namespace {

constexpr double kRes = 0.1, kHit = 0.6, kFree = -0.4, kClamp = 4, kMaxRay = 8;
// 0.05 rad between beams: one beam crosses a 0.1 m cell from 2 m out.
constexpr double kCoarse = 0.05;

// A grid centred on the sensor at the origin.
OccupancyGrid Grid() {
  OccupancyGrid grid(kRes, 30, kHit, kFree, kClamp);
  grid.Recentre(0, 0);
  return grid;
}

double Increment(int beams_over_120_deg) { return (2 * M_PI / 3) / (beams_over_120_deg - 1); }

// A scan of a wall x = wall_x seen from the origin over ±60°, with `beams`
// beams, and optionally a post at (post_x, 0).
std::vector<OccupancyGrid::Return> WallScan(int beams, double wall_x, double post_x = 0) {
  std::vector<OccupancyGrid::Return> out;
  for (int b = 0; b < beams; ++b) {
    const double a = -M_PI / 3 + Increment(beams) * b;
    double r = wall_x / std::cos(a);
    if (post_x > 0 && std::abs(post_x * std::tan(a)) < 0.05) r = post_x / std::cos(a);
    out.push_back({r * std::cos(a), r * std::sin(a), true, b > 0});
  }
  return out;
}

TEST(OccupancyGridTest, EachBeamCrossingACellLowersIt) {
  for (int beams : {43, 768, 3600}) {
    const double inc = Increment(beams);
    OccupancyGrid grid = Grid();
    grid.Integrate(0, 0, WallScan(beams, 5), inc, kMaxRay);
    for (double x : {0.5, 2.0, 4.5}) {
      // A cell spans 4/pi / r radians on average over directions; the
      // table's bins are by squared distance in cells, so allow a bin's width.
      const double r = (x + 0.05) / kRes;
      const double want = std::max(kFree * std::max(1.0, 4 / M_PI / (r * inc)), -kClamp);
      EXPECT_NEAR(grid.LogOdds(x + 0.05, 0.05), want, std::abs(want) * 0.06)
          << beams << " beams, x=" << x;
    }
    EXPECT_FLOAT_EQ(grid.LogOdds(0.05, 0.05), -kClamp) << "every beam crosses the sensor's cell";
    EXPECT_FLOAT_EQ(grid.LogOdds(5.0, 0.02), kHit) << beams;
    EXPECT_EQ(grid.LogOdds(6.0, 0.02), 0.0) << "behind the wall is unknown";
    EXPECT_EQ(grid.LogOdds(-1.0, 0.02), 0.0) << "behind the sensor is unknown";
  }
}

TEST(OccupancyGridTest, RaysStopShortOfTheReturnAndAtMaxRay) {
  OccupancyGrid grid = Grid();
  grid.Integrate(0, 0, WallScan(768, 12), kCoarse, kMaxRay);
  EXPECT_FLOAT_EQ(grid.LogOdds(7.5, 0.02), kFree);
  EXPECT_EQ(grid.LogOdds(9.0, 0.02), 0.0);
  EXPECT_FLOAT_EQ(grid.LogOdds(12.0, 0.02), kHit);
}

TEST(OccupancyGridTest, AMovedPostIsForgottenAndAStandingOneIsKept) {
  OccupancyGrid grid = Grid();
  for (int i = 0; i < 10; ++i) grid.Integrate(0, 0, WallScan(768, 5, 3.0), kCoarse, kMaxRay);
  EXPECT_FLOAT_EQ(grid.LogOdds(3.0, 0.0), kClamp) << "hits clamp";
  // Neighbouring rays pass the post's cell; its own return keeps it.
  EXPECT_GT(grid.MaxLogOdds(3.0, 0.0, 0.05), 2.5);
  for (int i = 1; i <= 12; ++i) {
    grid.Integrate(0, 0, WallScan(768, 5), kCoarse, kMaxRay);
    EXPECT_NEAR(grid.LogOdds(3.0, 0.0), std::max(kClamp + i * kFree, -kClamp), 1e-5) << i;
  }
}

TEST(OccupancyGridTest, UnmarkedReturnsClearNothingAndAddNothing) {
  OccupancyGrid grid = Grid();
  auto scan = WallScan(768, 5, 2.0);
  for (auto& r : scan) r.mark_hit = std::abs(r.x - 2.0) > 0.01;  // the post is a person
  grid.Integrate(0, 0, scan, kCoarse, kMaxRay);
  EXPECT_EQ(grid.LogOdds(2.0, 0.0), 0.0);
  EXPECT_FLOAT_EQ(grid.LogOdds(3.0, 1.0), kFree);
}

TEST(OccupancyGridTest, MissingReturnsLeaveTheWedgeBetweenTheRaysUnknown) {
  // Beams 340–429 missing: the rays either side are 0.25 rad apart.
  OccupancyGrid grid = Grid();
  auto scan = WallScan(768, 5);
  scan.erase(scan.begin() + 340, scan.begin() + 430);
  scan[340].joined = false;
  grid.Integrate(0, 0, scan, Increment(768), kMaxRay);
  EXPECT_EQ(grid.LogOdds(3.05, 0.05), 0.0);
  EXPECT_LT(grid.LogOdds(3.05, 2.05), 0.0) << "beside the gap";
  EXPECT_LT(grid.LogOdds(0.05, 0.05), 0.0) << "the sensor's cell, which the rays cross";
}

TEST(OccupancyGridTest, ALoneReturnsRayLowersItsCellsOnce) {
  // A return with neither neighbour: one beam's look along its ray.
  OccupancyGrid grid = Grid();
  const std::vector<OccupancyGrid::Return> lone = {{5.0, 0.0, true, false}};
  grid.Integrate(0, 0, lone, Increment(768), kMaxRay);
  EXPECT_FLOAT_EQ(grid.LogOdds(2.05, 0.05), kFree) << "not the hundred beams of a fan there";
  EXPECT_FLOAT_EQ(grid.LogOdds(4.85, 0.05), kFree);
  EXPECT_EQ(grid.LogOdds(2.05, 0.25), 0.0) << "beside the ray";
}

TEST(OccupancyGridTest, AReturnThatIsNotFiniteBreaksTheFan) {
  OccupancyGrid grid = Grid();
  auto scan = WallScan(768, 5);
  // Straight ahead: no return (NaN) amid beams whose returns are infinitely far.
  for (int b = 370; b < 400; ++b) scan[b].x = std::numeric_limits<double>::infinity();
  scan[384].x = std::numeric_limits<double>::quiet_NaN();
  grid.Integrate(0, 0, scan, Increment(768), kMaxRay);
  EXPECT_EQ(grid.LogOdds(3.05, 0.05), 0.0);
  EXPECT_LT(grid.LogOdds(3.05, 2.05), 0.0);
  EXPECT_FLOAT_EQ(grid.LogOdds(5.0, 2.0), kHit);
}

TEST(OccupancyGridTest, RecentringKeepsWhatIsWhere) {
  OccupancyGrid grid = Grid();
  for (int i = 0; i < 5; ++i) grid.Integrate(0, 0, WallScan(768, 5, 2.0), kCoarse, kMaxRay);
  const double post = grid.LogOdds(2.0, 0.0), seen = grid.LogOdds(1.0, 0.0);
  grid.Recentre(5.0, 0.0);  // beyond the inner half: the contents shift
  EXPECT_EQ(grid.LogOdds(2.0, 0.0), post);
  EXPECT_EQ(grid.LogOdds(1.0, 0.0), seen);
  grid.Recentre(20.0, 0.0);
  EXPECT_EQ(grid.LogOdds(1.0, 0.0), 0.0) << "left the grid";
}

TEST(OccupancyGridTest, MaxLogOddsLooksOverTheFootprint) {
  OccupancyGrid grid = Grid();
  for (int i = 0; i < 5; ++i) grid.Integrate(0, 0, WallScan(768, 5, 2.0), kCoarse, kMaxRay);
  EXPECT_LT(grid.LogOdds(2.0, 0.25), 0.0);
  EXPECT_FLOAT_EQ(grid.MaxLogOdds(2.0, 0.25, 0.3), 5 * kHit);
  EXPECT_LT(grid.MaxLogOdds(2.0, 0.25, 0.1), 0.0) << "the post is beyond this footprint";
  EXPECT_EQ(grid.MaxLogOdds(100, 100, 0.3), 0.0) << "outside the grid";
}

}  // namespace
}  // namespace legd::tracking
