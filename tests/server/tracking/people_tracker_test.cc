// The tracker on synthetic scenes: ray-cast legs (6 cm circles with a gait)
// and leg-like clutter, segmented by the real segmenter; every cluster gets
// the same high leg score, as a per-scan classifier would give a chair leg.

#include "server/tracking/people_tracker.h"

#include <cmath>
#include <functional>
#include <map>

#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/perception/scan_segmenter.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::tracking {
namespace {

struct Walker {
  std::function<std::pair<double, double>(double)> centre;  // position at time t
  double heading = 0;                                       // walking direction (rad)
};

v1::DaemonConfig Defaults() {
  v1::DaemonConfig c;
  MaterializeDefaults(&c);
  return c;
}

// Two legs 0.2 m apart across the heading, swinging +-0.15 m along it.
void AddPerson(LaserScan* s, const Walker& w, double t) {
  const auto [cx, cy] = w.centre(t);
  const double hx = std::cos(w.heading), hy = std::sin(w.heading);
  const double swing = 0.15 * std::sin(2 * M_PI * 0.9 * t);
  for (int side : {-1, 1}) {
    const double along = side * swing;
    perception::testing::AddCircle(s, cx + along * hx - side * 0.1 * hy,
                                   cy + along * hy + side * 0.1 * hx, 0.06);
  }
}

struct Frame {
  double t;
  std::vector<TrackedPerson> people;
};

// Runs `seconds` at 10 Hz; `scene` draws each scan.
std::vector<Frame> RunScene(
    double seconds, const std::function<void(LaserScan*, double)>& scene,
    const v1::TrackerConfig& cfg = Defaults().tracker(),
    const std::function<bool(int)>& keep_scan = nullptr,
    const std::function<double(double t, double x, double y)>& score_at = nullptr) {
  PeopleTracker tracker(cfg);
  const auto seg = Defaults().perception().segmentation();
  std::vector<Frame> out;
  for (int k = 0; k * 0.1 < seconds; ++k) {
    const double t = k * 0.1;
    LaserScan s = perception::testing::EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
    // Walls of a 12 x 12 m room, so rays end somewhere and map free space.
    for (size_t i = 0; i < s.ranges_m.size(); ++i) {
      const double a = s.BeamAngle(i), dx = std::cos(a), dy = std::sin(a);
      double r = 1e9;
      if (dx > 0) r = std::min(r, 6 / dx);
      if (dx < 0) r = std::min(r, -6 / dx);
      if (dy > 0) r = std::min(r, 6 / dy);
      if (dy < 0) r = std::min(r, -6 / dy);
      s.ranges_m[i] = static_cast<float>(r);
    }
    scene(&s, t);
    s.acquisition_time = absl::FromUnixSeconds(1000) + absl::Milliseconds(100 * k);
    std::vector<LegDetection> dets;
    for (const auto& c : perception::SegmentScan(s, seg)) {
      if (c.points.size() > 60) continue;  // the walls
      const double width = std::hypot(c.points.back().x - c.points.front().x,
                                      c.points.back().y - c.points.front().y);
      LegDetection d{
          c.mean_x, c.mean_y, score_at ? score_at(t, c.mean_x, c.mean_y) : 0.9, {}, width};
      for (const auto& p : c.points) d.beams.push_back(p.beam);
      dets.push_back(d);
    }
    if (keep_scan && !keep_scan(k)) dets.clear();
    out.push_back({t, tracker.Update(s.acquisition_time, s, dets, std::nullopt)});
  }
  return out;
}

// The id of the reported person nearest (x, y) within `r`, or 0.
uint64_t IdNear(const Frame& f, double x, double y, double r = 0.5) {
  uint64_t best = 0;
  double best_d = r;
  for (const auto& p : f.people) {
    const double d = std::hypot(p.sensor_x - x, p.sensor_y - y);
    if (d < best_d) {
      best_d = d;
      best = p.id;
    }
  }
  return best;
}

// Walkers a and b for `seconds`: both tracked apart at `early_s`, and each
// still under its own id at the end.
bool BothKeepTheirIds(const Walker& a, const Walker& b, double seconds, double early_s,
                      const v1::TrackerConfig& cfg = Defaults().tracker()) {
  const auto frames = RunScene(
      seconds,
      [&](LaserScan* s, double t) {
        AddPerson(s, a, t);
        AddPerson(s, b, t);
      },
      cfg);
  const auto& early = frames[static_cast<size_t>(std::lround(early_s / 0.1))];
  const auto& late = frames.back();
  const uint64_t ida = IdNear(early, a.centre(early.t).first, a.centre(early.t).second);
  const uint64_t idb = IdNear(early, b.centre(early.t).first, b.centre(early.t).second);
  const uint64_t late_a = IdNear(late, a.centre(late.t).first, a.centre(late.t).second);
  const uint64_t late_b = IdNear(late, b.centre(late.t).first, b.centre(late.t).second);
  return ida != 0 && idb != 0 && ida != idb && late_a == ida && late_b == idb;
}

// When a walker at 2 m is first reported with `cfg`.
double FirstReported(const v1::TrackerConfig& cfg) {
  const Walker w{[](double t) { return std::make_pair(2.0, -1.0 + 0.8 * t); }, M_PI / 2};
  for (const auto& f : RunScene(
           4, [&](LaserScan*s, double t) { AddPerson(s, w, t); }, cfg)) {
    if (!f.people.empty()) return f.t;
  }
  return 1e9;
}

// The waits before a person starts and is reported are in seconds, so they
// mean the same at every scan rate (PerceptionPipelineTest runs 5-40 Hz).
TEST(PeopleTrackerTest, TheWaitsToStartAndReportAPersonAreSeconds) {
  const double by_default = FirstReported(Defaults().tracker());
  ASSERT_LT(by_default, 1.0);
  auto older = Defaults().tracker();
  older.set_min_leg_age_s(0.8);
  EXPECT_GE(FirstReported(older), 0.8);
  EXPECT_LE(FirstReported(older), by_default + 0.8 + 0.1);
  auto later = Defaults().tracker();
  later.set_confirm_s(1.0);
  EXPECT_GE(FirstReported(later), by_default + 1.0 - 1e-9);
  EXPECT_LE(FirstReported(later), by_default + 1.0 + 0.1);
}

// `updated` tells a person whose legs this scan saw from one reported on its
// prediction (legs missed for a few scans, not hidden by anything).
TEST(PeopleTrackerTest, UpdatedSaysWhetherThisScanSawThePerson) {
  const Walker w{[](double t) { return std::make_pair(2.0, -1.0 + 0.8 * t); }, M_PI / 2};
  // Detections of scans 20-22 dropped (a classifier that missed the legs).
  const auto frames = RunScene(
      3, [&](LaserScan* s, double t) { AddPerson(s, w, t); }, Defaults().tracker(),
      [](int k) { return k < 20 || k > 22; });
  ASSERT_EQ(frames[19].people.size(), 1u);
  EXPECT_TRUE(frames[19].people[0].updated);
  ASSERT_EQ(frames[21].people.size(), 1u) << "reported on its prediction";
  EXPECT_FALSE(frames[21].people[0].updated);
  EXPECT_EQ(frames[21].people[0].state, PersonState::kConfirmed);
  ASSERT_EQ(frames[25].people.size(), 1u);
  EXPECT_TRUE(frames[25].people[0].updated);
}

// What a person's legs looked like: the target lock learns who its target
// is from these. The scene's legs are 6 cm circles whose centres are 0.2 m
// across and up to 0.3 m along the walk apart.
TEST(PeopleTrackerTest, APersonReportsTheWidthAndSpacingOfTheLegsThisScanSaw) {
  const Walker w{[](double t) { return std::make_pair(2.0, -1.0 + 0.8 * t); }, M_PI / 2};
  const auto frames = RunScene(
      3, [&](LaserScan* s, double t) { AddPerson(s, w, t); }, Defaults().tracker(),
      [](int k) { return k < 20 || k > 22; });
  int both = 0;
  for (size_t k = 10; k < frames.size(); ++k) {
    ASSERT_EQ(frames[k].people.size(), 1u) << k;
    const auto& p = frames[k].people[0];
    if (k >= 20 && k <= 22) {
      EXPECT_EQ(p.legs_seen, 0) << "no detections in scan " << k;
      EXPECT_EQ(p.leg_width_m, 0.0);
      continue;
    }
    ASSERT_GE(p.legs_seen, 1) << k;
    // The visible arc of a 6 cm leg at 2-3 m: most of its 12 cm diameter.
    EXPECT_GT(p.leg_width_m, 0.05) << k;
    EXPECT_LT(p.leg_width_m, 0.13) << k;
    if (p.legs_seen == 2 && p.leg_spacing_m > 0) {
      ++both;
      EXPECT_GT(p.leg_spacing_m, 0.15) << k;
      EXPECT_LT(p.leg_spacing_m, 0.40) << k;
    }
  }
  EXPECT_GT(both, 5);
}

TEST(PeopleTrackerTest, TwoPeopleCrossingKeepTheirIds) {
  const Walker a{[](double t) { return std::make_pair(3.0, -2.0 + 0.8 * t); }, M_PI / 2};
  const Walker b{[](double t) { return std::make_pair(3.6, 2.0 - 0.8 * t); }, -M_PI / 2};
  EXPECT_TRUE(BothKeepTheirIds(a, b, 5.0, 1.2));
}

// Two people whose paths cross with their centres 0.09-0.21 m apart at the
// closest (the simulation's walkers pass through each other; real tracks
// get as close when the legs mingle): each holds two legs of its own, so
// neither is a duplicate of the other. Taken for one, the younger was
// deleted and the other adopted its legs (`crossing` seed 2: the lock slid
// onto the interferer). (With B 0.15 m earlier, 0.30 m at the closest, the
// ids swap under either rule: not this rule's case. At 0.55 and 0.70 the
// ids held until each leg's cost took in its person's prediction and the
// hidden leg's last position (docs/tracking.md); since, the two people
// swap legs there while walking through each other, though neither is
// deleted as a duplicate. Both offsets kept here fail on the old rule.)
TEST(PeopleTrackerTest, TwoPeoplePassingCloseAreNotOnePersonTwice) {
  for (double b_start_y : {0.6, 0.65}) {
    SCOPED_TRACE(b_start_y);
    const Walker a{[](double t) { return std::make_pair(1.0 + 0.7 * t, 2.0); }, 0};
    const Walker b{[b_start_y](double t) { return std::make_pair(3.0, b_start_y + 0.42 * t); },
                   M_PI / 2};
    EXPECT_TRUE(BothKeepTheirIds(a, b, 6.0, 1.5));
  }
}

TEST(PeopleTrackerTest, TargetHiddenForOneSecondKeepsItsId) {
  // The target walks across at 4 m; an occluder stands still at 2 m in front
  // of the middle of its path, hiding it for about a second.
  const Walker target{[](double t) { return std::make_pair(4.0, -2.0 + 0.7 * t); }, M_PI / 2};
  const auto frames = RunScene(6.0, [&](LaserScan* s, double t) {
    AddPerson(s, target, t);
    perception::testing::AddCircle(s, 2.0, 0.0, 0.25);  // a wide post (not a leg)
  });
  const auto& before = frames[15];
  const uint64_t id = IdNear(before, target.centre(before.t).first, target.centre(before.t).second);
  ASSERT_NE(id, 0u);
  const auto& after = frames.back();
  EXPECT_EQ(IdNear(after, target.centre(after.t).first, target.centre(after.t).second), id);
}

TEST(PeopleTrackerTest, AConfirmedPersonTakesBackLegsTheClassifierDoubts) {
  // Confident legs for 1.5 s, then scores of 0.15 (a close leg with noisy
  // points, a far one with few), and the walker hidden behind a post for
  // about a second, long enough for its leg tracks to end. Coming out, its
  // new leg tracks are doubted: the person takes them back (same id) down
  // to min_leg_confidence_to_keep, and is lost without that hysteresis.
  const Walker w{[](double t) { return std::make_pair(4.0, -2.0 + 0.7 * t); }, M_PI / 2};
  const auto score = [](double t, double, double) { return t < 1.5 ? 0.9 : 0.15; };
  for (const bool hysteresis : {true, false}) {
    auto cfg = Defaults().tracker();
    if (!hysteresis) cfg.set_min_leg_confidence_to_keep(cfg.min_leg_confidence());
    const auto frames = RunScene(
        6.0,
        [&](LaserScan* s, double t) {
          AddPerson(s, w, t);
          perception::testing::AddCircle(s, 2.0, 0.0, 0.25);
        },
        cfg, nullptr, score);
    const auto& before = frames[15];
    const uint64_t id = IdNear(before, w.centre(before.t).first, w.centre(before.t).second);
    ASSERT_NE(id, 0u);
    const auto& after = frames.back();
    EXPECT_EQ(IdNear(after, w.centre(after.t).first, w.centre(after.t).second) == id, hysteresis)
        << (hysteresis ? "kept" : "the test must show the difference");
  }
}

// The motion and map rules alone (start_standing_pairs off): with every
// cluster scored 0.9, two chair legs 0.4 m apart are a standing pair by
// appearance, which is what the standing rule trades (tests below).
v1::TrackerConfig MotionAndMapRulesOnly() {
  auto cfg = Defaults().tracker();
  cfg.set_start_standing_pairs(false);
  return cfg;
}

TEST(PeopleTrackerTest, ChairLegBesideAStandingPersonNeverBecomesAPerson) {
  // The person walks in, then stands 0.4 m beside a chair leg for 3 s.
  const Walker p{[](double t) { return std::make_pair(2.5, std::min(0.0, -2.0 + 0.8 * t)); },
                 M_PI / 2};
  const auto frames = RunScene(
      6.0,
      [&](LaserScan* s, double t) {
        AddPerson(s, p, t);
        perception::testing::AddCircle(s, 2.5, 0.55, 0.025);  // chair leg
        perception::testing::AddCircle(s, 2.9, 0.55, 0.025);  // and its neighbour
      },
      MotionAndMapRulesOnly());
  int person_frames = 0;
  for (const auto& f : frames) {
    for (const auto& q : f.people) {
      EXPECT_GT(std::hypot(q.sensor_x - 2.5, q.sensor_y - 0.55), 0.25)
          << "chair leg tracked at t=" << f.t;
      EXPECT_GT(std::hypot(q.sensor_x - 2.9, q.sensor_y - 0.55), 0.25)
          << "chair leg tracked at t=" << f.t;
    }
    person_frames += IdNear(f, p.centre(f.t).first, p.centre(f.t).second) != 0;
  }
  EXPECT_GT(person_frames, 40);  // tracked while walking and while standing
}

// Two legs 0.3 m apart (two clusters) swaying by 1 cm: a person who stands.
void AddStandingPerson(LaserScan* s, double x, double y, double t) {
  const double sway = 0.01 * std::sin(2 * M_PI * 0.3 * t);
  perception::testing::AddCircle(s, x + sway, y - 0.15, 0.06);
  perception::testing::AddCircle(s, x + sway, y + 0.15, 0.06);
}

TEST(PeopleTrackerTest, APersonStandingFromFirstSightIsStartedOnAppearance) {
  // No motion and no free space seen at the person's place (the robot comes
  // upon someone who waits): only the standing rule starts them.
  for (const bool standing_rule : {true, false}) {
    auto cfg = Defaults().tracker();
    cfg.set_start_standing_pairs(standing_rule);
    const auto frames = RunScene(
        3.0, [](LaserScan* s, double t) { AddStandingPerson(s, 3.0, 1.0, t); }, cfg);
    int reported = 0;
    for (const auto& f : frames) reported += IdNear(f, 3.0, 1.0, 0.2) != 0;
    if (standing_rule) {
      EXPECT_GE(reported, static_cast<int>(frames.size()) - 3) << "started by the third scan";
    } else {
      EXPECT_EQ(reported, 0) << "the test must show the difference";
    }
  }
}

TEST(PeopleTrackerTest, AStandingPersonWhoNeverMovesExpiresAndDoesNotReturn) {
  // Furniture the classifier takes for two legs is a person by appearance:
  // for max_unproven_standing_s (10 s), never again.
  const auto cfg = Defaults().tracker();
  const auto frames = RunScene(
      16.0, [](LaserScan* s, double t) { AddStandingPerson(s, 3.0, 1.0, t); }, cfg);
  for (const auto& f : frames) {
    const bool reported = IdNear(f, 3.0, 1.0, 0.2) != 0;
    if (f.t > 0.5 && f.t < cfg.max_unproven_standing_s() - 0.5) {
      EXPECT_TRUE(reported) << "t=" << f.t;
    }
    if (f.t > cfg.max_unproven_standing_s() + 0.5) {
      EXPECT_FALSE(reported) << "t=" << f.t;
    }
  }
}

TEST(PeopleTrackerTest, AStandingPersonWhoWalksOffIsKept) {
  // Stands 8 s, then walks off at 0.8 m/s: moving proves it before
  // max_unproven_standing_s, so it keeps its id to the end (14 s).
  const Walker walk{[](double t) { return std::make_pair(3.0, -3.0 + 0.8 * (t - 8.0)); }, M_PI / 2};
  const auto frames = RunScene(14.0, [&](LaserScan* s, double t) {
    if (t < 8.0) {
      AddStandingPerson(s, 3.0, -3.0, t);
    } else {
      AddPerson(s, walk, t);
    }
  });
  const uint64_t id = IdNear(frames[20], 3.0, -3.0, 0.2);
  ASSERT_NE(id, 0u);
  const auto& last = frames.back();
  EXPECT_EQ(IdNear(last, walk.centre(last.t).first, walk.centre(last.t).second), id)
      << "t=" << last.t;
}

TEST(PeopleTrackerTest, LegLikeClutterRedetectedOnAKnownCellStartsNoStandingPerson) {
  // Two leg-sized posts scored 0.1 for 2 s (the map learns them), not
  // detected for 1 s (their leg tracks end; the map still sees them), then
  // scored 0.9: new leg tracks born on cells the map holds occupied.
  const auto frames = RunScene(
      6.0, [](LaserScan* s, double) { AddStandingPerson(s, 3.0, 1.0, 0.0); }, Defaults().tracker(),
      [](int k) { return k < 20 || k >= 30; },
      [](double t, double, double) { return t < 2.0 ? 0.1 : 0.9; });
  for (const auto& f : frames) EXPECT_TRUE(f.people.empty()) << "at t=" << f.t;
}

TEST(PeopleTrackerTest, APersonLetsGoOfStillLegsTheClassifierRejects) {
  // A walker stops at (2.5, 0) after 2.5 s and at 3 s is replaced, leg for
  // leg, by two thin posts the classifier rejects (0.02): the trap of a
  // person whose leg tracks were taken over by a chair's legs. The map
  // learns nothing from legs a person owns, so only letting go of still,
  // rejected legs (after release_static_doubted_leg_s) ends that person.
  const Walker w{[](double t) { return std::make_pair(2.5, std::min(0.0, -2.0 + 0.8 * t)); },
                 M_PI / 2};
  for (const bool release : {true, false}) {
    auto cfg = Defaults().tracker();
    if (!release) cfg.set_release_static_doubted_leg_s(0);
    const auto frames = RunScene(
        10.0,
        [&](LaserScan* s, double t) {
          if (t < 3.0) {
            AddPerson(s, w, t);
          } else {
            perception::testing::AddCircle(s, 2.4, 0.0, 0.03);
            perception::testing::AddCircle(s, 2.6, 0.0, 0.03);
          }
        },
        cfg, nullptr, [](double t, double, double) { return t < 3.0 ? 0.9 : 0.02; });
    ASSERT_NE(IdNear(frames[25], 2.5, 0.0), 0u);
    EXPECT_EQ(IdNear(frames.back(), 2.5, 0.0) == 0, release)
        << (release ? "let go" : "the test must show the difference");
  }
}

TEST(PeopleTrackerTest, APersonLetsGoOfALegLikePostItPickedUpInPassing) {
  // A coat stand (a 10 cm post, which the classifier scores like a leg) at
  // (3, 0): its track starts no one (no motion, no free space seen there)
  // and the map learns its cell occupied. A walker passes behind it,
  // 0.15-0.3 m away, and goes on; its person took the post as a leg and
  // stayed on it (messy_indoor seeds 76, 81 and 178 left a person, and the
  // lock, on the room's coat stand for the rest of the run).
  for (const double offset : {0.15, 0.22, 0.3}) {
    const Walker w{
        [=](double t) { return std::make_pair(3.0 + offset, std::min(4.0, -3.0 + 0.9 * t)); },
        M_PI / 2};
    for (const bool release : {true, false}) {
      auto cfg = Defaults().tracker();
      if (!release) cfg.set_release_leg_on_clutter_s(0);
      const auto frames = RunScene(
          14.0,
          [&](LaserScan* s, double t) {
            perception::testing::AddCircle(s, 3.0, 0.0, 0.05);
            AddPerson(s, w, t);
          },
          cfg);
      ASSERT_NE(IdNear(frames[15], 3.0 + offset, -1.65), 0u) << "the walker is tracked";
      EXPECT_EQ(IdNear(frames[10], 3.0, 0.0, 0.3), 0u) << "the post alone is no one";
      EXPECT_EQ(IdNear(frames.back(), 3.0, 0.0, 0.3) == 0, release)
          << "offset " << offset << ": "
          << (release ? "let go" : "the test must show the difference");
    }
  }
}

TEST(PeopleTrackerTest, APersonDropsALegTakenBySomeoneElse) {
  // A stands at (3, 0). Its leg at (3, 0.1) goes unseen for two scans while
  // a passer-by steps out right beside it (3.4, 0.3) and walks off along +x
  // at 1 m/s: A's coasting leg track is the only one in reach and takes the
  // passer-by's leg. Two legs farther apart than one person's can be
  // (max_leg_separation_m, 1.2 m) are not one person's: A lets the faster
  // go, having slid at most about half that after it (0.57 m measured;
  // without the rule A is dragged 1.0 m before the leg leaves its reach).
  // Detections are given directly (no scan: the map stays unknown, A starts
  // as a standing pair).
  PeopleTracker tracker(Defaults().tracker());
  const LaserScan empty = perception::testing::EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
  double worst = 0;
  uint64_t id = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.1 * k;
    std::vector<LegDetection> dets = {{3.0, -0.1, 0.9, {}}};
    if (k < 20) dets.push_back({3.0, 0.1, 0.9, {}});
    if (k >= 22) dets.push_back({3.0, 0.1, 0.9, {}});  // seen again: a new track
    if (k >= 20) dets.push_back({3.4 + 1.0 * (t - 2.0), 0.3, 0.9, {}});
    const auto people = tracker.Update(absl::FromUnixSeconds(1000) + absl::Milliseconds(100 * k),
                                       empty, dets, std::nullopt);
    for (const auto& p : people) {
      if (id == 0 && std::hypot(p.x - 3.0, p.y) < 0.2) id = p.id;
      if (p.id == id) worst = std::max(worst, std::hypot(p.x - 3.0, p.y));
    }
  }
  ASSERT_NE(id, 0u);
  EXPECT_LT(worst, 0.75) << "A slid after the stray leg";
}

// A walker stops dead just as one leg goes out of sight (behind the other,
// or behind someone). That leg's track coasts on at walking speed; a
// person updated with the mean of its legs' estimates, seen or not, ran
// ahead after it (and, in the room, after whichever passer-by's leg the
// coasting track then took). Updated from its seen legs only, it stays.
TEST(PeopleTrackerTest, APersonFollowsItsSeenLegNotAHiddenOneCoastingOn) {
  const auto centre = [](double t) { return std::min(t, 2.0) * 1.0 - 1.0; };  // x; stops at 1 m
  const auto frames = RunScene(3.0, [&](LaserScan* s, double t) {
    const double cx = centre(t), cy = 2.5;
    const double swing = t < 2.0 ? 0.15 * std::sin(2 * M_PI * 0.9 * t) : 0.0;
    perception::testing::AddCircle(s, cx + swing, cy - 0.1, 0.06);
    if (t < 2.0) perception::testing::AddCircle(s, cx - swing, cy + 0.1, 0.06);
  });
  double worst = 0;
  for (const auto& f : frames) {
    if (f.t < 2.05 || f.t > 2.6) continue;
    ASSERT_EQ(f.people.size(), 1u) << "t = " << f.t;
    worst =
        std::max(worst, std::hypot(f.people[0].sensor_x - centre(f.t), f.people[0].sensor_y - 2.5));
  }
  EXPECT_LT(worst, 0.2) << "the person ran ahead of where it stopped";
}

// A walker whose front leg disappears for one scan in every five (merged
// with another's leg, or behind the other leg): measured by the seen leg
// alone the person jumps half a stride back each time; with the hidden leg
// where it was last seen, it stays near its centre. The jump made a
// passer-by's leg look more like the target's (`crossing`).
TEST(PeopleTrackerTest, APersonMissingALegForAScanStaysOnItsCentre) {
  const auto worst_error = [](const v1::TrackerConfig& cfg) {
    const auto centre = [](double t) { return -1.5 + 0.6 * t; };
    const auto frames = RunScene(
        4.0,
        [&](LaserScan* s, double t) {
          const int k = static_cast<int>(std::lround(t / 0.1));
          perception::testing::AddCircle(s, centre(t) - 0.25, 2.4, 0.06);  // a long stride, held
          if (k < 15 || k % 5 != 0) perception::testing::AddCircle(s, centre(t) + 0.25, 2.6, 0.06);
        },
        cfg);
    double worst = 0;
    for (const auto& f : frames) {
      if (f.t < 1.5) continue;
      if (f.people.size() != 1) return 1e9;
      worst = std::max(worst,
                       std::hypot(f.people[0].sensor_x - centre(f.t), f.people[0].sensor_y - 2.5));
    }
    return worst;
  };
  v1::TrackerConfig seen_leg_alone = Defaults().tracker();
  seen_leg_alone.set_hidden_leg_memory_s(0);
  const double with_memory = worst_error(Defaults().tracker());
  const double without = worst_error(seen_leg_alone);
  EXPECT_LT(with_memory, 0.12);
  EXPECT_GT(without, with_memory + 0.05) << "the scene does not show the difference";
}

TEST(PeopleTrackerTest, TwoPeopleSideBySideStayTwo) {
  const Walker a{[](double t) { return std::make_pair(-2.0 + 0.9 * t, 2.0); }, 0};
  const Walker b{[](double t) { return std::make_pair(-2.0 + 0.9 * t, 2.5); }, 0};
  const auto frames = RunScene(4.5, [&](LaserScan* s, double t) {
    AddPerson(s, a, t);
    AddPerson(s, b, t);
  });
  int both = 0, late_frames = 0;
  for (size_t k = frames.size() / 2; k < frames.size(); ++k) {
    const auto& f = frames[k];
    ++late_frames;
    const uint64_t ia = IdNear(f, a.centre(f.t).first, a.centre(f.t).second, 0.3);
    const uint64_t ib = IdNear(f, b.centre(f.t).first, b.centre(f.t).second, 0.3);
    both += ia != 0 && ib != 0 && ia != ib;
  }
  EXPECT_GE(both, late_frames * 8 / 10);
}

TEST(PeopleTrackerTest, FlickeringFalseClusterStartsNoPerson) {
  // A leg-like object that is seen in every other scan and jitters by 5 cm.
  const auto frames = RunScene(5.0, [&](LaserScan* s, double t) {
    const int k = static_cast<int>(std::lround(t * 10));
    if (k % 2 == 0) perception::testing::AddCircle(s, 3.0 + 0.05 * ((k / 2) % 2), -1.0, 0.05);
  });
  for (const auto& f : frames) EXPECT_TRUE(f.people.empty()) << "at t=" << f.t;
}

TEST(PeopleTrackerTest, EgoMotionKeepsAStaticSceneStatic) {
  // The sensor drives forward at 1 m/s past two static posts; with its pose
  // given, the posts do not move in the fixed frame and start nobody (by
  // motion: two leg-sized posts at first sight are a standing pair).
  PeopleTracker tracker(MotionAndMapRulesOnly());
  const auto seg = Defaults().perception().segmentation();
  for (int k = 0; k < 40; ++k) {
    const double sx = 0.1 * k;
    LaserScan s = perception::testing::EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
    perception::testing::AddCircle(&s, 3.0 - sx, 1.0, 0.06);
    perception::testing::AddCircle(&s, 3.0 - sx, 1.25, 0.06);
    s.acquisition_time = absl::FromUnixSeconds(1000) + absl::Milliseconds(100 * k);
    std::vector<LegDetection> dets;
    for (const auto& c : perception::SegmentScan(s, seg))
      dets.push_back({c.mean_x, c.mean_y, 0.95, {}});
    const auto people = tracker.Update(s.acquisition_time, s, dets, Rigid2{sx, 0, 0});
    EXPECT_TRUE(people.empty()) << "scan " << k;
  }
}

}  // namespace
}  // namespace legd::tracking
