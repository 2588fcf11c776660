#include "server/following/target_signature.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace legd::following {
namespace {

// A person's two legs in one cluster, or a leg merged with a passer-by's,
// look up to 0.2-0.3 m wider than one leg, for a few scans; a coat or a
// post a track took over is 0.4 m or more wider, scan after scan. So the
// width cue is the share of recent scans wider than the learnt width by
// kWideMarginM, and this share is the tolerance.
constexpr double kWideMarginM = 0.15;
constexpr double kWideShareTolerance = 0.75;
constexpr double kStandingExtraM = 0.15;
// Below these a gait cue's spread is noise, not the person: a stride's
// average moves by a few cm, speed by the walker's changes of pace.
constexpr double kSpacingFloorM = 0.08;
constexpr double kSpeedFloorMps = 0.25;
// Tolerance = this many spreads (or the floor).
constexpr double kSpreads = 3.0;
// Slower than this the tracker's speed is mostly noise and a stride has no
// spacing worth the name: speed and spacing are learnt from walking only.
constexpr double kWalkingMps = 0.3;

}  // namespace

void PersonLook::Average::Add(double x, double dt_s, double tau_s, bool mean_first) {
  // Time-weighted, an exponential average over tau from the first value.
  // `mean_first`: until tau is seen, the plain mean of what was seen - for
  // the signature's long memory, which from its first value would stay
  // near that value (one phase of a stride) for many seconds.
  const double ewma = weight <= 0 ? 1.0 : 1.0 - std::exp(-dt_s / tau_s);
  const double a = mean_first && weight + dt_s > 0 ? std::max(ewma, dt_s / (weight + dt_s)) : ewma;
  const double dev = std::abs(x - mean);
  mean += a * (x - mean);
  spread = weight <= 0 ? 0.0 : spread + a * (dev - spread);
  weight = std::min(weight + dt_s, 5 * tau_s);
}

void PersonLook::Add(const tracking::TrackedPerson& p, double dt_s, double wide_above_m) {
  dt_s = std::clamp(dt_s, 0.0, 1.0);
  if (!p.updated || p.legs_seen == 0) return;
  width_.Add(p.leg_width_m, dt_s, width_tau_s_, mean_first_);
  const double speed = std::hypot(p.vx, p.vy);
  // Standing with its feet together a person is one cluster of both legs,
  // 0.2 m wider than one: wide, then, is wider still.
  const double mark = speed >= kWalkingMps ? wide_above_m : wide_above_m + kStandingExtraM;
  wide_.Add(p.leg_width_m > mark ? 1.0 : 0.0, dt_s, width_tau_s_, mean_first_);
  if (speed >= kWalkingMps) {
    speed_.Add(speed, dt_s, gait_tau_s_, mean_first_);
    if (p.leg_spacing_m > 0) spacing_.Add(p.leg_spacing_m, dt_s, gait_tau_s_, mean_first_);
  }
}

std::string SignatureFit::Describe() const {
  if (cue.empty()) return "nothing to compare";
  return absl::StrFormat("%s %.1f tolerances off", cue, distance);
}

double TargetSignature::WideAbove() const { return learned_.width_m() + kWideMarginM; }

SignatureFit TargetSignature::Compare(const PersonLook& look, double min_weight_s,
                                      double min_gait_s, bool width_only) const {
  SignatureFit fit;
  const auto cue = [&](const char* name, double learned_w, double learned, double spread,
                       double floor, double w, double x) {
    if (learned_w < min_gait_s || w < min_gait_s) return;
    const double tol = std::max(kSpreads * spread, floor);
    const double off = std::abs(x - learned);
    if (fit.cue.empty() || off / tol > fit.distance) {
      fit.distance = off / tol;
      fit.cue = name;
    }
  };
  const PersonLook& l = learned_;
  // A leg seen at a grazing angle or half hidden looks narrower, never
  // wider: only wider scans count against a look.
  if (l.width_weight() >= min_weight_s && look.width_weight() >= min_weight_s) {
    fit.distance = look.wide_share() / kWideShareTolerance;
    fit.cue = "width";
  }
  if (width_only) return fit;
  cue("spacing", l.spacing_weight(), l.spacing_m(), l.spacing_spread_m(), kSpacingFloorM,
      look.spacing_weight(), look.spacing_m());
  cue("speed", l.speed_weight(), l.speed_mps(), l.speed_spread_mps(), kSpeedFloorMps,
      look.speed_weight(), look.speed_mps());
  return fit;
}

}  // namespace legd::following
