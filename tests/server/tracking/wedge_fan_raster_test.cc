#include "server/tracking/wedge_fan_raster.h"

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "gtest/gtest.h"

namespace legd::tracking {
namespace {

using Cells = std::set<std::pair<int, int>>;  // (row, column)
using Vertex = WedgeFanRaster::Vertex;

// Whether triangle abc meets the unit square at (col, row): by separating
// axes (the square's two, the triangle's three edge normals).
bool TouchesCell(double ax, double ay, double bx, double by, double cx, double cy, int col,
                 int row) {
  const double px[3] = {ax, bx, cx}, py[3] = {ay, by, cy};
  const double qx[4] = {col + 0.0, col + 1.0, col + 1.0, col + 0.0};
  const double qy[4] = {row + 0.0, row + 0.0, row + 1.0, row + 1.0};
  auto separated = [&](double nx, double ny) {
    double tmin = 1e300, tmax = -1e300, smin = 1e300, smax = -1e300;
    for (int i = 0; i < 3; ++i) {
      tmin = std::min(tmin, nx * px[i] + ny * py[i]);
      tmax = std::max(tmax, nx * px[i] + ny * py[i]);
    }
    for (int i = 0; i < 4; ++i) {
      smin = std::min(smin, nx * qx[i] + ny * qy[i]);
      smax = std::max(smax, nx * qx[i] + ny * qy[i]);
    }
    return tmax < smin || smax < tmin;
  };
  if (separated(1, 0) || separated(0, 1)) return false;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (separated(py[j] - py[i], px[i] - px[j])) return false;
  }
  return true;
}

bool Lone(const std::vector<Vertex>& fan, size_t i) {
  return !fan[i].joined && !fan[(i + 1) % fan.size()].joined;
}

// The definition: a cell of the fan is one a wedge between the sensor and
// two joined neighbours touches; a lone return's ray (neither neighbour
// joined) touches its own cells.
Cells BruteForceWedges(double sx, double sy, const std::vector<Vertex>& fan, int n) {
  Cells out;
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      for (size_t i = 0; i < fan.size(); ++i) {
        if (!fan[i].joined) continue;
        const Vertex& prev = fan[i == 0 ? fan.size() - 1 : i - 1];
        if (TouchesCell(sx, sy, prev.x, prev.y, fan[i].x, fan[i].y, col, row)) {
          out.insert({row, col});
          break;
        }
      }
    }
  }
  return out;
}

std::multiset<std::pair<int, int>> BruteForceRays(double sx, double sy,
                                                  const std::vector<Vertex>& fan, int n) {
  std::multiset<std::pair<int, int>> out;
  for (size_t i = 0; i < fan.size(); ++i) {
    if (!Lone(fan, i)) continue;
    for (int row = 0; row < n; ++row) {
      for (int col = 0; col < n; ++col) {
        if (TouchesCell(sx, sy, fan[i].x, fan[i].y, fan[i].x, fan[i].y, col, row))
          out.insert({row, col});
      }
    }
  }
  return out;
}

struct Rasterised {
  Cells wedges;
  std::multiset<std::pair<int, int>> rays;
};

Rasterised Raster(WedgeFanRaster* raster, double sx, double sy, const std::vector<Vertex>& fan,
                  int n) {
  Rasterised out;
  auto check = [n](int row, int begin, int end) {
    EXPECT_GE(row, 0);
    EXPECT_LT(row, n);
    EXPECT_GE(begin, 0);
    EXPECT_LE(end, n);
  };
  raster->Fill(
      sx, sy, fan, n,
      [&](int row, int begin, int end) {
        check(row, begin, end);
        for (int col = begin; col < end; ++col) {
          EXPECT_TRUE(out.wedges.insert({row, col}).second)
              << "cell produced twice: " << row << "," << col;
        }
      },
      [&](int row, int begin, int end) {
        check(row, begin, end);
        for (int col = begin; col < end; ++col) out.rays.insert({row, col});
      });
  return out;
}

// Beams in angular order over `span` (at most a turn), reaches at random,
// a chain broken now and then as missing returns break it.
std::vector<Vertex> RandomFan(std::mt19937* rng, double sx, double sy, int beams, double span,
                              bool closes) {
  std::uniform_real_distribution<double> reach(0.0, 40.0), u(0.0, 1.0);
  std::vector<Vertex> fan;
  const double start = 2 * M_PI * u(*rng);
  for (int b = 0; b < beams; ++b) {
    const double a = start + span * b / beams;
    const double r = u(*rng) < 0.1 ? 0.0 : reach(*rng);
    fan.push_back({sx + r * std::cos(a), sy + r * std::sin(a), b > 0 && u(*rng) > 0.05});
  }
  if (closes) fan.front().joined = true;
  return fan;
}

TEST(WedgeFanRasterTest, TakesTheCellsTheWedgesTouchOnRandomScans) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-10.0, 70.0);
  WedgeFanRaster raster;  // one raster for all: its scratch must not leak between scans
  for (int trial = 0; trial < 60; ++trial) {
    const double sx = pos(rng), sy = pos(rng);
    const bool closes = trial % 3 == 0;
    const double span = closes ? 2 * M_PI : (0.5 + 5.5 * (trial % 7) / 6.0);
    const auto fan = RandomFan(&rng, sx, sy, 30 + trial * 7, span, closes);
    const Rasterised got = Raster(&raster, sx, sy, fan, 60);
    EXPECT_EQ(got.wedges, BruteForceWedges(sx, sy, fan, 60)) << "trial " << trial;
    EXPECT_EQ(got.rays, BruteForceRays(sx, sy, fan, 60)) << "trial " << trial;
  }
}

TEST(WedgeFanRasterTest, AClosedTurnFillsTheDiscAroundTheSensor) {
  std::vector<Vertex> fan;
  const int beams = 3600;
  for (int b = 0; b < beams; ++b) {
    const double a = 2 * M_PI * b / beams;
    fan.push_back({50.2 + 20 * std::cos(a), 50.3 + 20 * std::sin(a), true});
  }
  WedgeFanRaster raster;
  const Cells cells = Raster(&raster, 50.2, 50.3, fan, 100).wedges;
  // The disc and the cells its rim passes through: about pi (r + 0.5)^2.
  EXPECT_NEAR(static_cast<double>(cells.size()), M_PI * 20.5 * 20.5, 60);
  EXPECT_TRUE(cells.count({50, 50}));  // the sensor's own cell
  EXPECT_TRUE(cells.count({50, 70}));  // the rim passes x = 70.2
  EXPECT_FALSE(cells.count({50, 71}));
}

TEST(WedgeFanRasterTest, UnjoinedNeighboursLeaveTheirWedgeButNotTheirRays) {
  // Two chains, 0–45° and 90–135°: between them only the bounding rays.
  std::vector<Vertex> fan;
  for (int chain = 0; chain < 2; ++chain) {
    for (int b = 0; b <= 45; ++b) {
      const double a = (chain * 90 + b) * M_PI / 180;
      fan.push_back({10 + 30 * std::cos(a), 10 + 30 * std::sin(a), b > 0});
    }
  }
  WedgeFanRaster raster;
  const Cells cells = Raster(&raster, 10, 10, fan, 60).wedges;
  auto at = [&](double deg, double r) {
    const double a = deg * M_PI / 180;
    return cells.count({static_cast<int>(10 + r * std::sin(a)),
                        static_cast<int>(10 + r * std::cos(a))}) > 0;
  };
  EXPECT_TRUE(at(20, 20));
  EXPECT_TRUE(at(110, 20));
  EXPECT_FALSE(at(67, 20));
  EXPECT_FALSE(at(200, 5));
}

TEST(WedgeFanRasterTest, ALoneRayTakesTheCellsItCrossesAndNoWedge) {
  WedgeFanRaster raster;
  const Rasterised none = Raster(&raster, 5, 5, {}, 10);
  EXPECT_TRUE(none.wedges.empty());
  EXPECT_TRUE(none.rays.empty());
  const Rasterised ray = Raster(&raster, 5.5, 5.5, {{8.5, 5.7, false}}, 10);
  EXPECT_TRUE(ray.wedges.empty());
  EXPECT_EQ(ray.rays, (std::multiset<std::pair<int, int>>{{5, 5}, {5, 6}, {5, 7}, {5, 8}}));
  // Two lone rays through the sensor's cell: it comes once for each.
  const Rasterised two = Raster(&raster, 5.5, 5.5, {{8.5, 5.7, false}, {5.7, 8.5, false}}, 10);
  EXPECT_EQ(two.rays.count({5, 5}), 2u);
}

TEST(WedgeFanRasterTest, FarAndHugeVerticesAreClipped) {
  WedgeFanRaster raster;
  const std::vector<Vertex> fan = {{-1e12, 3, false}, {1e12, 1e12, true}, {4, 1e15, true}};
  const Rasterised got = Raster(&raster, 3.5, 3.5, fan, 8);
  EXPECT_FALSE(got.wedges.empty());
  EXPECT_TRUE(got.wedges.count({3, 3}));
}

TEST(WedgeFanRasterTest, OneRasterServesGridsOfAnySize) {
  WedgeFanRaster raster;
  std::mt19937 rng(5);
  for (int n : {60, 17, 60, 3}) {
    const auto fan = RandomFan(&rng, n / 2.0, n / 2.0, 90, 5.0, false);
    const Rasterised got = Raster(&raster, n / 2.0, n / 2.0, fan, n);
    EXPECT_EQ(got.wedges, BruteForceWedges(n / 2.0, n / 2.0, fan, n)) << n;
  }
}

}  // namespace
}  // namespace legd::tracking
