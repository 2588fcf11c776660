#pragma once

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "base/scan_frame.h"
#include "legd/v1/perception.pb.h"
#include "legd/v1/tracking.pb.h"
#include "server/perception/leg_classifier_interface.h"
#include "tools/train/labelled_clusters.h"

namespace legd::train {

// How a recording labels its own clusters (legd-train --adapt): which
// tracked people count as walkers, and which cells as fixed clutter.
struct SelfLabelOptions {
  double map_resolution_m = 0.05;
  // Clusters whose mean lies farther from the sensor are not labelled, and
  // the map counts beams only this far.
  double max_range_m = 8;
  // A person is a walker, whose legs are positives, when it was reported for
  // at least min_track_s, got at least min_travel_m from where it started and
  // stood on cells the recording saw free (more passes than hits) in at least
  // min_free_share of its positions.
  double min_track_s = 1.0;
  double min_travel_m = 1.0;
  double min_free_share = 0.6;
  // A walker's legs: in every scan it is reported as seen (not coasting
  // behind an occluder), the clusters nearest it, at most two, within
  // leg_radius_m of it and not on fixed clutter.
  double leg_radius_m = 0.4;
  double max_leg_width_m = 0.5;
  // A cell is fixed clutter when it held a return in at least
  // min_static_share of the scans that saw it at all (hits + passes), and in
  // scans spanning at least min_static_s; a cluster is when at least
  // min_static_points of its points lie on such cells and no tracked person
  // is within person_clearance_m of it.
  double min_static_share = 0.8;
  double min_static_s = 2.0;
  double min_static_points = 0.8;
  double person_clearance_m = 0.6;
  // Whether the frames' poses place the scans in a fixed frame (odometry, or
  // motion estimated from the scans). Without one nothing can be seen to
  // stay put or to walk, and the labels fall back on the tracker alone:
  // walkers are people tracked for at least min_unplaced_track_s, clutter
  // every cluster farther than unplaced_clearance_m from everyone it reports
  // (so a person the tracker misses throughout teaches the model wrongly:
  // weaker labels, said so in legd-train's report).
  bool fixed_frame = true;
  double min_unplaced_track_s = 10.0;
  double unplaced_clearance_m = 1.0;
  // The last holdout_share of the scans is labelled into `held_out`, not the
  // training sets: the before / after figures.
  double holdout_share = 0.3;
  // The group every cluster gets (never one of the shipped training set's,
  // so cross-validation never holds these out).
  int group = 1000;
};

struct SelfLabelStats {
  int scans = 0;
  int people = 0;   // tracked people reported at least once
  int walkers = 0;  // of them, those that qualified as walkers
  int positives = 0;
  int negatives = 0;
  // With annotated frames (the simulation, benchmark bags): labels checked
  // against the ground truth, which the labelling itself never reads. A
  // positive is confirmed when an annotated person is within leg_radius_m
  // of it; a negative is wrong when one is within person_clearance_m.
  bool annotated = false;
  int positives_near_truth = 0;
  int negatives_near_truth = 0;
};

struct SelfLabels {
  std::vector<LabelledCluster> positives, negatives;  // for training
  std::vector<LabelledCluster> held_out_positives,
      held_out_negatives;  // the last holdout_share of scans
  SelfLabelStats stats;
};

// Labels the clusters of a recording with no labels of its own: runs the
// pipeline (the given classifier, the tracker) over every scan and builds a
// map of the whole recording (recording_map.h); then legs of walkers are
// positives and clusters on fixed clutter are negatives. The clusters are
// segmented and described exactly as the shipped training set's
// (labelled_clusters.h), so they can join it. Frames without a pose are
// taken in a fixed sensor frame (a moving robot needs odometry).
absl::StatusOr<SelfLabels> SelfLabel(const std::vector<ScanFrame>& frames,
                                     const v1::PerceptionConfig& perception,
                                     const v1::TrackerConfig& tracker,
                                     std::unique_ptr<perception::LegClassifierInterface> classifier,
                                     const SelfLabelOptions& options);

}  // namespace legd::train
