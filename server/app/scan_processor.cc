#include "server/app/scan_processor.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "base/status_macros.h"
#include "server/model_store/model_file.h"
#include "server/perception/leg_classifier_factory.h"

namespace legd::app {
namespace {

std::string ModelName(const v1::ClassifierConfig& cc) {
  return !perception::ClassifierNeedsModel(cc.kind()) ? "rules"
         : cc.model_path().empty()                    ? "built-in"
                                                      : cc.model_path();
}

}  // namespace

absl::StatusOr<std::unique_ptr<ScanProcessor>> ScanProcessor::Create(
    const v1::DaemonConfig& config, const std::string& dataset_path, metrics::Registry* m) {
  std::unique_ptr<ScanProcessor> p(new ScanProcessor());
  ASSIGN_OR_RETURN(auto classifier,
                   model_store::LoadLegClassifier(config.perception().classifier()));
  p->pipeline_ = std::make_unique<pipeline::PerceptionPipeline>(
      config.perception(), config.tracker(), std::move(classifier));
  auto protocol = evaluation::ResolveProtocol(dataset_path, config.source().mot_protocol(), {},
                                              /*refuse_unknown=*/false);
  if (!protocol.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("source.mot_protocol: ", protocol.status().message()));
  }
  p->protocol_ = *protocol;
  const auto& cc = config.perception().classifier();
  p->classifier_ = absl::AsciiStrToLower(
      absl::StripPrefix(v1::ClassifierKind_Name(cc.kind()), "CLASSIFIER_KIND_"));
  p->running_ = cc;
  // Counts only: the daemon runs for days, and every event kept would grow
  // it by ~100 per second on a busy scene.
  p->mot_ = std::make_unique<evaluation::ClearMotAccumulator>(
      p->protocol_.conventions, evaluation::ClearMotAccumulator::Records::kCountsOnly);

  p->scans_total_ = m->NewCounterFamily("legd_scans_total", "Scans processed")->Add({});
  auto* lat =
      m->NewHistogramFamily("legd_stage_latency_seconds", "Wall-clock time of each per-scan stage",
                            metrics::kStageLatencyBuckets);
  p->segment_latency_ = lat->Add({{"stage", "segment"}});
  p->classify_latency_ = lat->Add({{"stage", "classify"}});
  p->track_latency_ = lat->Add({{"stage", "track"}});
  p->people_gauge_ =
      m->NewGaugeFamily("legd_tracked_people", "People reported in the last scan")->Add({});
  p->clusters_gauge_ = m->NewGaugeFamily("legd_clusters", "Clusters in the last scan")->Add({});
  const auto counter = [m](const char* name, const char* help) {
    return m->NewCounterFamily(name, help)->Add({});
  };
  p->mot_gt_ = counter("legd_mot_ground_truth_total", "Annotated objects seen (CLEAR MOT g)");
  p->mot_matches_ =
      counter("legd_mot_matches_total", "Correspondences, switches included (CLEAR MOT c)");
  p->mot_misses_ = counter("legd_mot_misses_total", "Annotated objects without a track");
  p->mot_fp_ = counter("legd_mot_false_positives_total",
                       "Tracks without an annotated object (0 when only the target is annotated)");
  p->mot_switches_ = counter("legd_mot_id_switches_total", "Identity switches");
  p->mot_distance_ = counter("legd_mot_match_distance_meters_total",
                             "Sum of correspondence distances, metres (MOTP = this / matches)");
  auto* reloads =
      m->NewCounterFamily("legd_model_reloads_total", "Daemon.ReloadModel calls, by result");
  p->reloads_ok_ = reloads->Add({{"result", "ok"}});
  p->reloads_refused_ = reloads->Add({{"result", "refused"}});
  return p;
}

std::string ScanProcessor::model() const {
  std::lock_guard<std::mutex> l(model_mu_);
  return ModelName(running_);
}

absl::Status ScanProcessor::ReloadModel(const std::string& path, std::string* previous) {
  std::lock_guard<std::mutex> one_at_a_time(reload_mu_);
  v1::ClassifierConfig next;
  {
    std::lock_guard<std::mutex> l(model_mu_);
    next = running_;
  }
  if (!perception::ClassifierNeedsModel(next.kind())) {
    reloads_refused_->Increment();
    return absl::FailedPreconditionError("the geometric classifier has no model to reload");
  }
  if (!path.empty()) next.set_model_path(path);
  // Read and checked off the scan thread: a slow disk delays no scan.
  auto classifier = model_store::LoadLegClassifier(next);
  if (!classifier.ok()) {
    reloads_refused_->Increment();
    return absl::Status(classifier.status().code(), absl::StrCat("model ", ModelName(next), ": ",
                                                                 classifier.status().message()));
  }
  {
    std::lock_guard<std::mutex> l(pipeline_mu_);
    pipeline_->set_classifier(std::move(*classifier));
  }
  std::lock_guard<std::mutex> l(model_mu_);
  if (previous != nullptr) *previous = ModelName(running_);
  running_ = next;
  reloads_ok_->Increment();
  return absl::OkStatus();
}

pipeline::PipelineOutput ScanProcessor::Process(const ScanFrame& f,
                                                const std::optional<Rigid2>& pose, size_t index) {
  pipeline::PipelineOutput out;
  {
    std::lock_guard<std::mutex> l(pipeline_mu_);
    out = pipeline_->Process(f.scan, pose);
  }
  segment_latency_->Observe(out.times.segment_s);
  classify_latency_->Observe(out.times.classify_s);
  track_latency_->Observe(out.times.track_s);
  scans_total_->Increment();
  people_gauge_->Set(static_cast<double>(out.people.size()));
  clusters_gauge_->Set(static_cast<double>(out.clusters.size()));
  ++scans_;
  people_ = out.people.size();
  {
    std::lock_guard<std::mutex> l(rate_mu_);
    recent_.push_back(f.scan.acquisition_time);
    if (recent_.size() > 21) recent_.pop_front();
  }

  if (f.annotated) CountMot(f, index, out);
  return out;
}

void ScanProcessor::CountMot(const ScanFrame& f, size_t index,
                             const pipeline::PipelineOutput& out) {
  std::vector<PersonPosition> hyp;
  for (const auto& p : out.people)
    hyp.push_back({static_cast<int64_t>(p.id), p.sensor_x, p.sensor_y});
  mot_->UpdatePositions(static_cast<int64_t>(index), f.ground_truth, hyp);
  const evaluation::MotSummary& s = mot_->running();
  mot_gt_->Increment(static_cast<double>(s.ground_truth - last_.ground_truth));
  mot_matches_->Increment(static_cast<double>(s.detections() - last_.detections()));
  mot_misses_->Increment(static_cast<double>(s.misses - last_.misses));
  if (!protocol_.ignore_false_positives()) {
    mot_fp_->Increment(static_cast<double>(s.false_positives - last_.false_positives));
  }
  mot_switches_->Increment(static_cast<double>(s.switches - last_.switches));
  mot_distance_->Increment(s.distance_sum - last_.distance_sum);
  last_ = s;
  if (s.ground_truth > 0 && !protocol_.ignore_false_positives()) mota_ = s.mota();
}

double ScanProcessor::scan_rate_hz() const {
  std::lock_guard<std::mutex> l(rate_mu_);
  if (recent_.size() < 2) return 0;
  const double span = absl::ToDoubleSeconds(recent_.back() - recent_.front());
  return span > 0 ? static_cast<double>(recent_.size() - 1) / span : 0;
}

void ScanProcessor::UpdateConfig(const v1::PerceptionConfig& perception,
                                 const v1::TrackerConfig& tracker) {
  std::lock_guard<std::mutex> l(pipeline_mu_);
  pipeline_->set_config(perception, tracker);
}

}  // namespace legd::app
