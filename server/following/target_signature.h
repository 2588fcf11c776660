#pragma once

#include <limits>
#include <string>

#include "server/tracking/people_tracker.h"

namespace legd::following {

// How a tracked person looks in the scans: the width of its leg clusters
// averaged over the last `width_tau_s` seconds, and over `gait_tau_s` (a
// stride or more: the distance between the legs swings with each step) the
// distance between its two legs when both are seen apart and its walking
// speed. Each cue has its own weight, as a scan may see no legs or one.
class PersonLook {
 public:
  // `mean_first`: the plain mean until tau is seen (Average::Add).
  PersonLook(double width_tau_s, double gait_tau_s, bool mean_first = false)
      : width_tau_s_(width_tau_s), gait_tau_s_(gait_tau_s), mean_first_(mean_first) {}

  // One scan's look at `p`, `dt_s` after the previous one; a leg width over
  // `wide_above_m` counts as wide (wide_share).
  void Add(const tracking::TrackedPerson& p, double dt_s,
           double wide_above_m = std::numeric_limits<double>::infinity());

  // Seconds of observation behind each cue (saturating at a few tau).
  double width_weight() const { return width_.weight; }
  double width_m() const { return width_.mean; }
  double width_spread_m() const { return width_.spread; }
  // The share of the recent scans (width_tau_s) whose legs looked wide
  // (standing: 0.15 m wider than that, as two legs in one cluster are).
  double wide_share() const { return wide_.mean; }
  double spacing_weight() const { return spacing_.weight; }
  double spacing_m() const { return spacing_.mean; }
  double spacing_spread_m() const { return spacing_.spread; }
  double speed_weight() const { return speed_.weight; }
  double speed_mps() const { return speed_.mean; }
  double speed_spread_mps() const { return speed_.spread; }

 private:
  // An exponentially forgetting mean and mean absolute deviation.
  struct Average {
    double mean = 0, spread = 0, weight = 0;
    void Add(double x, double dt_s, double tau_s, bool mean_first);
  };
  double width_tau_s_, gait_tau_s_;
  bool mean_first_;
  Average width_, wide_, spacing_, speed_;
};

// How far a look is from the target's signature: the largest of its cues'
// distances, each in units of that cue's tolerance (1 = at the edge), and
// which cue it was.
struct SignatureFit {
  double distance = 0;
  std::string cue;  // "width", "spacing", "speed" or "" (nothing to compare)
  std::string Describe() const;
};

// Who the target is (issue: never lose the person you follow): its look,
// learned slowly while the lock is sure of it, and compared with how a
// track looks now. A track that fits the prediction but not the signature
// is not the target. Pure.
class TargetSignature {
 public:
  TargetSignature() : learned_(kLearnTauS, kLearnTauS, /*mean_first=*/true) {}

  void Reset() { *this = TargetSignature(); }
  // One scan of the sure target.
  void Learn(const tracking::TrackedPerson& p, double dt_s) { learned_.Add(p, dt_s); }
  // Wider legs than this are not the target's: a look whose recent scans
  // are mostly wider has taken over something else (Compare).
  double WideAbove() const;
  // Enough of the target seen (signature_learn_s of leg widths) to judge by.
  bool Ready(double learn_s) const { return learned_.width_weight() >= learn_s; }
  // The width is compared once `min_weight_s` of it is seen on both sides,
  // the gait cues (spacing, speed) once `min_gait_s` is (a stride or more:
  // a shorter average is one phase of the stride). `width_only`: the width
  // alone (it changes at once when a track takes over something else).
  SignatureFit Compare(const PersonLook& look, double min_weight_s, double min_gait_s,
                       bool width_only = false) const;

  const PersonLook& learned() const { return learned_; }

 private:
  static constexpr double kLearnTauS = 20.0;
  PersonLook learned_;
};

}  // namespace legd::following
