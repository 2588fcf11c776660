#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "legd/v1/perception.pb.h"
#include "legd/v1/tracking.pb.h"
#include "server/perception/leg_classifier_interface.h"
#include "server/perception/leg_detector.h"
#include "server/tracking/people_tracker.h"

namespace legd::pipeline {

// Wall-clock cost of each stage of one scan, for metrics and tools.
struct StageTimes {
  double segment_s = 0;
  double classify_s = 0;  // features + classification
  double detect_s = 0;    // segment_s + classify_s
  double track_s = 0;
};

struct PipelineOutput {
  std::vector<perception::LegCandidate> clusters;
  std::vector<tracking::TrackedPerson> people;
  StageTimes times;
};

// One scan in, classified clusters and tracked people out: the per-scan work
// of the daemon, shared with legd-eval so offline figures are the daemon's.
// Pure apart from timing the stages with a monotonic clock.
class PerceptionPipeline {
 public:
  PerceptionPipeline(const v1::PerceptionConfig& perception, const v1::TrackerConfig& tracker,
                     std::unique_ptr<perception::LegClassifierInterface> classifier);

  PipelineOutput Process(const LaserScan& scan, const std::optional<Rigid2>& pose);

  const perception::LegClassifierInterface& classifier() const { return *classifier_; }
  // Daemon.UpdateConfig: new detection and tracker settings from the next
  // scan on (the classifier and the tracks stay).
  void set_config(const v1::PerceptionConfig& perception, const v1::TrackerConfig& tracker) {
    perception_ = perception;
    tracker_.set_config(tracker);
  }
  // Another classifier from the next scan on; the tracks stay.
  void set_classifier(std::unique_ptr<perception::LegClassifierInterface> classifier) {
    classifier_ = std::move(classifier);
  }

 private:
  v1::PerceptionConfig perception_;
  std::unique_ptr<perception::LegClassifierInterface> classifier_;
  tracking::PeopleTracker tracker_;
};

}  // namespace legd::pipeline
