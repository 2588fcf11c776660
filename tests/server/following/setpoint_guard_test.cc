// The setpoint guard decides on the host's monotonic clock from arrival:
// what the sensor or the wall clock say never keeps the wheels turning.

#include "server/following/setpoint_guard.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd::following {
namespace {

MonoTime M(double s) { return MonoTime::FromEpoch(absl::Hours(5) + absl::Seconds(s)); }
const absl::Time kWall = absl::FromUnixSeconds(1'700'000'000);
constexpr absl::Duration kNoNominal = absl::ZeroDuration();

VelocitySetpoint Moving(double v = 0.8) {
  VelocitySetpoint s;
  s.linear_mps = v;
  s.left_wheel_mps = s.right_wheel_mps = v;
  return s;
}

// 20 Hz arrivals from t = 0 to t = 1.
void Feed(SetpointGuard* g, absl::Duration nominal = kNoNominal) {
  for (int i = 0; i <= 20; ++i) ASSERT_TRUE(g->Offer(Moving(), M(i * 0.05), nominal, g->epoch()));
}

TEST(SetpointGuardTest, AStaleScanZeroesTheWheelsWithinTwoScanPeriods) {
  SetpointGuard g(1.5);
  Feed(&g);
  EXPECT_NEAR(absl::ToDoubleSeconds(g.timeout()), 0.075, 1e-9);
  // The scans stop at t = 1.0: one period later the setpoint still holds,
  // two periods later the wheels are at zero, saying why.
  EXPECT_EQ(g.Command(M(1.05), kWall).linear_mps, 0.8);
  const auto stale = g.Command(M(1.1), kWall);
  EXPECT_EQ(stale.left_wheel_mps, 0);
  EXPECT_EQ(stale.right_wheel_mps, 0);
  EXPECT_EQ(stale.limit_reason, LimitReason::kStaleScan);
  EXPECT_EQ(stale.time, kWall) << "a zero is stamped with the wall time only for the API";
  // The instant it goes stale, for the motor loop to wake at: the age must
  // stay below the timeout, so at the instant itself the wheels stop.
  ASSERT_TRUE(g.stale_at().has_value());
  EXPECT_EQ(*g.stale_at(), M(1.0) + g.timeout());
  EXPECT_EQ(g.Command(*g.stale_at() - absl::Microseconds(1), kWall).linear_mps, 0.8);
  EXPECT_EQ(g.Command(*g.stale_at(), kWall).limit_reason, LimitReason::kStaleScan);
  EXPECT_FALSE(SetpointGuard(1.5).stale_at().has_value());
}

TEST(SetpointGuardTest, TheSourcesConfiguredPeriodWinsOverArrivals) {
  // A source configured for 20 Hz whose scans come in bursts: the timeout
  // is 1.5 x 50 ms whatever the gaps were.
  SetpointGuard g(1.5);
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(g.Offer(Moving(), M(i * 0.5), absl::Milliseconds(50), g.epoch()));
  }
  EXPECT_EQ(g.timeout(), absl::Milliseconds(75));
  EXPECT_EQ(g.Command(M(4.5 + 0.074), kWall).linear_mps, 0.8);
  EXPECT_EQ(g.Command(M(4.5 + 0.075), kWall).limit_reason, LimitReason::kStaleScan);
}

TEST(SetpointGuardTest, SlowArrivalsNeverStretchTheAgeLimitPastFiveHertz) {
  // A feeder at 1 Hz: the measured period would let 1.5 s old data drive.
  SetpointGuard g(1.5);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(g.Offer(Moving(), M(i), kNoNominal, g.epoch()));
  EXPECT_EQ(g.period(), absl::Milliseconds(200));
  EXPECT_EQ(g.Command(M(9 + 0.299), kWall).linear_mps, 0.8);
  EXPECT_EQ(g.Command(M(9 + 0.3), kWall).limit_reason, LimitReason::kStaleScan);
  // Nor does a configured period claim more.
  ASSERT_TRUE(g.Offer(Moving(), M(10), absl::Seconds(2), g.epoch()));
  EXPECT_EQ(g.period(), absl::Milliseconds(200));
}

TEST(SetpointGuardTest, TwoScansInOneReadOrOneDroppedScanDoNotMoveThePeriod) {
  SetpointGuard g(1.5);
  Feed(&g);
  // A burst: two arrivals at the same instant, then a scan lost.
  ASSERT_TRUE(g.Offer(Moving(), M(1.05), kNoNominal, g.epoch()));
  ASSERT_TRUE(g.Offer(Moving(), M(1.05), kNoNominal, g.epoch()));
  ASSERT_TRUE(g.Offer(Moving(), M(1.15), kNoNominal, g.epoch()));
  EXPECT_EQ(g.period(), absl::Milliseconds(50));
}

TEST(SetpointGuardTest, ArrivalsAtTheSameInstantAreFreshThenStale) {
  SetpointGuard g(1.5);
  ASSERT_TRUE(g.Offer(Moving(), M(0), kNoNominal, g.epoch()));
  ASSERT_TRUE(g.Offer(Moving(), M(0), kNoNominal, g.epoch()));
  // Every gap zero: the period is zero and nothing is fresh. Stopping is
  // the safe reading of data whose rate cannot be told.
  EXPECT_EQ(g.Command(M(0), kWall).limit_reason, LimitReason::kStaleScan);
}

TEST(SetpointGuardTest, AnOlderArrivalNeverMakesTheSetpointLastLonger) {
  SetpointGuard g(1.5);
  Feed(&g, absl::Milliseconds(50));
  // Offered late with an arrival from before the newest one: refused.
  EXPECT_FALSE(g.Offer(Moving(), M(0.5), absl::Milliseconds(50), g.epoch()));
  EXPECT_EQ(*g.latest_arrival(), M(1.0));
  EXPECT_EQ(g.Command(M(1.075), kWall).limit_reason, LimitReason::kStaleScan);
}

// A newer scan (by sequence) whose arrival date runs back behind the last
// one's (that one's date a wake's latency late, this one's exact): its
// setpoint is the newest decision and is taken, aged from its own earlier
// date, so it goes stale sooner, not later. Its gap is not a period.
TEST(SetpointGuardTest, ANewerScanDatedBeforeTheLastIsTakenAndAgesFromItsOwnDate) {
  SetpointGuard g(1.5);
  VelocitySetpoint s = Moving(0.8);
  s.scan_sequence = 7;
  ASSERT_TRUE(g.Offer(s, M(1.0), kNoNominal, g.epoch()));
  VelocitySetpoint newer = Moving(0.5);
  newer.scan_sequence = 8;
  ASSERT_TRUE(g.Offer(newer, M(0.999), kNoNominal, g.epoch()));
  EXPECT_EQ(g.Command(M(1.0005), kWall).linear_mps, 0.5) << "the newer decision holds";
  EXPECT_EQ(*g.latest_arrival(), M(0.999));
  // No negative gap came into the median: the period is still unknown
  // (100 ms), the timeout 150 ms, from the earlier date.
  EXPECT_EQ(g.period(), absl::Milliseconds(100));
  EXPECT_EQ(g.Command(M(1.1485), kWall).linear_mps, 0.5);
  EXPECT_EQ(g.Command(M(1.1495), kWall).limit_reason, LimitReason::kStaleScan)
      << "stale from 0.999, not 1.0";
  // A newer scan's stop wins the same way.
  VelocitySetpoint stop;
  stop.scan_sequence = 9;
  stop.limit_reason = LimitReason::kObstacle;
  ASSERT_TRUE(g.Offer(stop, M(0.998), kNoNominal, g.epoch()));
  EXPECT_EQ(g.Command(M(1.0), kWall).limit_reason, LimitReason::kObstacle);
  s.scan_sequence = 6;  // an older scan, offered late: refused
  EXPECT_FALSE(g.Offer(s, M(0.997), kNoNominal, g.epoch()));
  EXPECT_EQ(g.Command(M(1.0), kWall).limit_reason, LimitReason::kObstacle);
  // The newest sequence seen is kept: a lower one arriving later (another
  // numbering) does not let an old scan in after it.
  s.scan_sequence = 5;
  ASSERT_TRUE(g.Offer(s, M(1.01), kNoNominal, g.epoch()));
  s.scan_sequence = 8;  // below 9, dated before 1.01
  EXPECT_FALSE(g.Offer(s, M(1.005), kNoNominal, g.epoch()));
}

TEST(SetpointGuardTest, EmergencyStopFaultAndShutdownWin) {
  SetpointGuard g(1.5);
  ASSERT_TRUE(g.Offer(Moving(0.5), M(0), kNoNominal, g.epoch()));
  EXPECT_EQ(g.Command(M(0.01), kWall).limit_reason, LimitReason::kNone);
  g.SetDriverFault(true);
  EXPECT_EQ(g.Command(M(0.01), kWall).limit_reason, LimitReason::kDriverFault);
  g.SetEmergencyStop(true);
  EXPECT_EQ(g.Command(M(0.01), kWall).limit_reason, LimitReason::kEmergencyStop);
  g.Shutdown();
  EXPECT_EQ(g.Command(M(0.01), kWall).limit_reason, LimitReason::kShutdown);
  EXPECT_EQ(g.Command(M(0.01), kWall).linear_mps, 0);
  SetpointGuard fresh(1.5);
  EXPECT_EQ(fresh.Command(M(0), kWall).linear_mps, 0);  // nothing offered yet
  EXPECT_EQ(fresh.Command(M(0), kWall).limit_reason, LimitReason::kNoTarget);
}

TEST(SetpointGuardTest, ASetpointFromBeforeAnEmergencyStopIsNeverSentAfterIt) {
  SetpointGuard g(1.5);
  const uint64_t before = g.epoch();
  ASSERT_TRUE(g.Offer(Moving(), M(0), kNoNominal, before));
  // The controller starts a step, an e-stop comes and goes meanwhile.
  const uint64_t during_step = g.epoch();
  g.SetEmergencyStop(true);
  g.SetEmergencyStop(false);
  // Cleared within the timeout: the setpoint held from before must not
  // come back, nor the one that step computes.
  EXPECT_EQ(g.Command(M(0.01), kWall).linear_mps, 0);
  EXPECT_FALSE(g.Offer(Moving(), M(0.01), kNoNominal, during_step));
  EXPECT_EQ(g.Command(M(0.02), kWall).linear_mps, 0);
  // A setpoint computed after the clear moves the wheels again.
  EXPECT_TRUE(g.Offer(Moving(), M(0.03), kNoNominal, g.epoch()));
  EXPECT_EQ(g.Command(M(0.04), kWall).linear_mps, 0.8);
}

TEST(SetpointGuardTest, ASetpointFromBeforeAFaultClearedIsNeverSentAfterIt) {
  SetpointGuard g(1.5);
  const uint64_t e = g.epoch();
  g.SetDriverFault(true);
  g.SetDriverFault(false);
  EXPECT_FALSE(g.Offer(Moving(), M(0), kNoNominal, e));
  EXPECT_EQ(g.Command(M(0.01), kWall).linear_mps, 0);
  // Setting what is already set starts no epoch.
  const uint64_t now = g.epoch();
  g.SetDriverFault(false);
  g.SetEmergencyStop(false);
  EXPECT_EQ(g.epoch(), now);
}

TEST(SetpointGuardTest, ANonFiniteSetpointNeverReachesTheWheels) {
  for (const double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    SetpointGuard g(1.5);
    for (int field = 0; field < 4; ++field) {
      VelocitySetpoint s = Moving();
      double* fields[] = {&s.linear_mps, &s.angular_radps, &s.left_wheel_mps, &s.right_wheel_mps};
      *fields[field] = bad;
      ASSERT_TRUE(g.Offer(s, M(field * 0.05), kNoNominal, g.epoch()));
      const VelocitySetpoint c = g.Command(M(field * 0.05 + 0.01), kWall);
      EXPECT_EQ(c.limit_reason, LimitReason::kInvalidSetpoint) << "field " << field << " = " << bad;
      EXPECT_EQ(c.left_wheel_mps, 0);
      EXPECT_EQ(c.right_wheel_mps, 0);
    }
  }
}

// A robot with a front (0) and a back (1) LiDAR that both watch the stop
// zone, at 10 Hz and 20 Hz, each configured so.
constexpr absl::Duration kFrontPeriod = absl::Milliseconds(100);
constexpr absl::Duration kBackPeriod = absl::Milliseconds(50);

TEST(SetpointGuardSeveralLidarsTest, NoMotionBeforeEveryLidarOfTheStopZoneDelivered) {
  SetpointGuard g(1.5, {true, true});
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(g.Offer(Moving(), M(i * 0.1), kFrontPeriod, g.epoch(), 0));
  const auto c = g.Command(M(0.91), kWall);
  EXPECT_EQ(c.linear_mps, 0) << "nothing is known yet of what is behind";
  EXPECT_EQ(c.limit_reason, LimitReason::kStaleScan);
  ASSERT_TRUE(g.Offer(Moving(), M(0.92), kBackPeriod, g.epoch(), 1));
  EXPECT_EQ(g.Command(M(0.93), kWall).linear_mps, 0.8);
}

TEST(SetpointGuardSeveralLidarsTest,
     OneSilentLidarOfTheStopZoneStopsTheWheelsWithinTwoOfItsPeriods) {
  SetpointGuard g(1.5, {true, true});
  // Both stream until t = 1; then the back one falls silent at its last
  // scan, t = 1.0, while the front one goes on to t = 2.
  for (int i = 0; i <= 20; ++i)
    ASSERT_TRUE(g.Offer(Moving(), M(i * 0.05), kBackPeriod, g.epoch(), 1));
  for (int i = 0; i <= 20; ++i) {
    ASSERT_TRUE(g.Offer(Moving(), M(i * 0.1 + 0.01), kFrontPeriod, g.epoch(), 0));
    const MonoTime now = M(i * 0.1 + 0.011);
    const bool back_fresh = now < M(1.0) + 1.5 * kBackPeriod;
    EXPECT_EQ(g.Command(now, kWall).linear_mps, back_fresh ? 0.8 : 0)
        << "at " << i * 0.1 + 0.011 << " s";
  }
  EXPECT_EQ(g.Command(M(2.02), kWall).limit_reason, LimitReason::kStaleScan);
  // The age limit of the oldest watcher, for the motor loop to wake at.
  EXPECT_EQ(*g.stale_at(), M(1.0) + 1.5 * kBackPeriod);
  EXPECT_EQ(*g.latest_arrival(), M(1.0));
  EXPECT_EQ(g.timeout(0), 1.5 * kFrontPeriod);
  EXPECT_EQ(g.timeout(1), 1.5 * kBackPeriod);
}

TEST(SetpointGuardSeveralLidarsTest, ALidarThatDoesNotWatchTheStopZoneOnlyFeedsTracking) {
  SetpointGuard g(1.5, {true, false});
  ASSERT_TRUE(g.Offer(Moving(), M(0.0), kFrontPeriod, g.epoch(), 0));
  // The side LiDAR never delivered; then it delivers once and stops.
  EXPECT_EQ(g.Command(M(0.05), kWall).linear_mps, 0.8);
  ASSERT_TRUE(g.Offer(Moving(0.5), M(0.06), kBackPeriod, g.epoch(), 1));
  EXPECT_EQ(g.Command(M(0.07), kWall).linear_mps, 0.5);
  // Its setpoint still ages with the front LiDAR's latest scan.
  EXPECT_EQ(g.Command(M(0.15), kWall).linear_mps, 0);
}

TEST(SetpointGuardSeveralLidarsTest, EachLidarsArrivalsOnlyGoForwards) {
  SetpointGuard g(1.5, {true, true});
  ASSERT_TRUE(g.Offer(Moving(), M(1.00), kFrontPeriod, g.epoch(), 0));
  // The back LiDAR's scan arrived a little before the front's, processed after: fine.
  EXPECT_TRUE(g.Offer(Moving(), M(0.99), kBackPeriod, g.epoch(), 1));
  // But never older than that LiDAR's own newest.
  EXPECT_FALSE(g.Offer(Moving(), M(0.98), kBackPeriod, g.epoch(), 1));
  EXPECT_FALSE(g.Offer(Moving(), M(1.2), kBackPeriod, g.epoch(), 2)) << "no such LiDAR";
}

}  // namespace
}  // namespace legd::following
