// legd-eval: CLEAR MOT of detector + tracker on an annotated bag or a
// simulated scenario, (--follow) the closed following loop in simulation, or
// (--clusters) the classifier alone on labelled cluster data.
//   legd-eval --dataset=bag://PATH.bag --detector=default [--json]
//   legd-eval --dataset=sim://messy_indoor --follow --seeds=1-20
//   legd-eval --clusters=POS.bag,... [--negatives=NEG.bag,...] [--negative_topics=/neg_scan]

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "base/status_macros.h"
#include "drivers/bag/annotated_bag.h"
#include "legd/v1/config.pb.h"
#include "nlohmann/json.hpp"
#include "proto/config_rules.h"
#include "server/config/config_loader.h"
#include "server/model_store/model_file.h"
#include "server/perception/leg_classifier_factory.h"
#include "sim/sim_uri.h"
#include "tools/eval/closed_loop_run.h"
#include "tools/eval/cluster_evaluation.h"
#include "tools/eval/dataset_loader.h"
#include "tools/eval/evaluation_run.h"

ABSL_FLAG(std::string, dataset, "",
          "bag://PATH[?topic=/scan] of an annotated leg_tracker_benchmarks bag, or "
          "sim://SCENARIO[?seed=N&duration_s=D] of a simulated scenario, or "
          "mcap://PATH.mcap[?sensor=NAME] of a legd recording (--record; no annotations)");
ABSL_FLAG(std::string, detector, "",
          "geometric | svdd | dwsvdd | default (empty: the classifier of --config as written, else "
          "default)");
ABSL_FLAG(std::string, models_dir, "",
          "Folder with svdd/dwsvdd/default.legmodel (empty: the models built into legd-eval)");
ABSL_FLAG(
    std::string, config, "",
    "Optional legd config: its perception and tracker sections are used; --detector, if given, "
    "replaces its classifier kind and model");
ABSL_FLAG(std::string, protocol, "leigh2015", "leigh2015 | pymotmetrics");
ABSL_FLAG(std::string, annotated, "",
          "Who the dataset annotates: all (every visible person; unannotated tracks are false "
          "positives) or "
          "target (only the followed person). Empty: known from the dataset (the "
          "leg_tracker_benchmarks bags, "
          "sim://), else refused");
ABSL_FLAG(
    std::string, bearing_window_deg, "",
    "LO,HI: score only people at bearings in [LO, HI] degrees (the sector the annotators covered). "
    "Empty: the dataset's known window, else the whole scan");
ABSL_FLAG(int, first_frame, 0, "First scan to run (0-based)");
ABSL_FLAG(int, frames, 0, "Number of scans to run (0 = to the end)");
ABSL_FLAG(bool, json, false, "Print one JSON object instead of text");
ABSL_FLAG(
    bool, follow, false,
    "sim:// only: run the closed loop (lock the scenario's target after 1 s, follow it with the "
    "config's following section) and report the distance band, the lock and the clearance");
ABSL_FLAG(bool, ground_truth_people, false,
          "--follow: the lock sees the simulated people instead of the tracker's (the controller's "
          "ceiling)");
ABSL_FLAG(std::string, seeds, "",
          "--follow: seeds to run, e.g. 1-20 or 1,4,7 (empty: the dataset's seed)");
ABSL_FLAG(bool, trace, false, "Print ground truth and tracked people per frame on stderr");
ABSL_FLAG(std::vector<std::string>, clusters, {},
          "Score the classifier alone on labelled clusters: leg_tracker-style extracted bags "
          "(LaserScans on "
          "/training_scan, leg cluster means as a PoseArray on /leg_cluster_positions); prints ROC "
          "AUC, TPR at "
          "1 % and 5 % FPR and TPR / FPR at the detector's decision");
ABSL_FLAG(
    std::vector<std::string>, negatives, {},
    "--clusters: people-free bags whose every cluster is clutter (empty: the --clusters bags)");
ABSL_FLAG(std::vector<std::string>, negative_topics, std::vector<std::string>({"/neg_scan"}),
          "--clusters: the LaserScan topics of the negative bags");
ABSL_FLAG(double, max_range_m, 5.0, "--clusters: negatives farther than this are dropped");
ABSL_FLAG(double, match_radius_m, 0.1,
          "--clusters: a cluster is a labelled leg when its mean lies this near a label");

namespace {

int Fail(const absl::Status& s, int code = 1) {
  std::cerr << "legd-eval: " << s.message() << "\n";
  return code;
}

// "1-20", "1,4,7" or "3".
absl::StatusOr<std::vector<uint32_t>> ParseSeeds(const std::string& text) {
  std::vector<uint32_t> out;
  for (absl::string_view part : absl::StrSplit(text, ',')) {
    const std::vector<std::string> ends = absl::StrSplit(part, absl::MaxSplits('-', 1));
    uint32_t lo = 0, hi = 0;
    if (!absl::SimpleAtoi(ends[0], &lo) ||
        !absl::SimpleAtoi(ends.size() > 1 ? ends[1] : ends[0], &hi) || hi < lo || hi - lo > 10000) {
      return absl::InvalidArgumentError(
          absl::StrCat("--seeds: '", part, "' is not N or N-M (M >= N)"));
    }
    for (uint32_t s = lo; s <= hi; ++s) out.push_back(s);
  }
  return out;
}

// --follow: one closed-loop run per seed, then what the test demands of
// each (docs/following.md) counted over the runs.
int Follow(const legd::sim::SimUri& uri, const legd::v1::DaemonConfig& config,
           const std::vector<uint32_t>& seeds, bool json) {
  std::vector<double> bands;
  int passed = 0, lock_kept = 0, never_lost = 0, clear = 0;
  nlohmann::json runs = nlohmann::json::array();
  for (uint32_t seed : seeds) {
    auto r = legd::eval::RunClosedLoop(uri.scenario, seed, uri.duration_s, config, 1.0,
                                       absl::GetFlag(FLAGS_ground_truth_people));
    if (!r.ok()) return Fail(r.status());
    const bool ok = r->passed();
    bands.push_back(r->in_band_fraction());
    passed += ok;
    lock_kept += r->lock_kept();
    never_lost += r->lost_at_scan < 0;
    clear += r->clear_of_everyone();
    if (json) {
      runs.push_back({{"seed", seed},
                      {"scans", r->scans},
                      {"in_band", r->in_band_fraction()},
                      {"locked", r->locked},
                      {"locked_on_target", r->locked_on_target},
                      {"longest_off_target_scans", r->longest_off_target_scans},
                      {"first_off_target_scan", r->first_off_target_scan},
                      {"first_off_target_person", r->first_off_target_person},
                      {"lost_at_scan", r->lost_at_scan},
                      {"closest_m", r->closest_to_anyone_m},
                      {"between", r->between},
                      {"longest_hidden_s", r->longest_hidden_s},
                      {"hidden_over_1s", r->hidden_over_1s},
                      {"passed", ok}});
    } else {
      legd::eval::PrintClosedLoop(
          *r, absl::StrCat(uri.scenario_name, " seed ", seed, ok ? " PASS" : " FAIL"), std::cout);
    }
  }
  std::vector<double> sorted = bands;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.empty() ? 0 : sorted[sorted.size() / 2];
  const int n = static_cast<int>(seeds.size());
  if (json) {
    std::cout << nlohmann::json{{"dataset", uri.scenario_name},
                                {"runs", runs},
                                {"passed", passed},
                                {"median_in_band", median},
                                {"lock_kept", lock_kept},
                                {"never_lost", never_lost},
                                {"clear", clear}}
                     .dump()
              << "\n";
  } else {
    std::cout << absl::StrFormat(
        "%s, %d runs of %.0f s: passed %d | in band median %.1f %% (min %.1f, max %.1f) | lock "
        "kept on the "
        "target %d | never lost %d | never closer than 0.5 m %d\n",
        uri.scenario_name, n, uri.duration_s, passed, 100 * median, 100 * sorted.front(),
        100 * sorted.back(), lock_kept, never_lost, clear);
  }
  return 0;
}

absl::StatusOr<legd::evaluation::ScoringChoice> ScoringChoiceFromFlags() {
  legd::evaluation::ScoringChoice c;
  if (const std::string a = absl::GetFlag(FLAGS_annotated); !a.empty()) {
    ASSIGN_OR_RETURN(auto parsed, legd::evaluation::ParseAnnotated(a));
    c.annotated = parsed;
  }
  if (const std::string w = absl::GetFlag(FLAGS_bearing_window_deg); !w.empty()) {
    ASSIGN_OR_RETURN(auto parsed, legd::evaluation::ParseBearingWindowDeg(w));
    c.bearing_window_deg = parsed;
  }
  return c;
}

// "all visible people, bearing [-80, 12] deg" for the report.
std::string DescribeScoring(const legd::evaluation::BenchmarkProtocol& p) {
  std::string s = p.ignore_false_positives() ? "the target only" : "everyone";
  if (const auto& w = p.bearing_window_deg)
    absl::StrAppendFormat(&s, ", bearing [%g, %g] deg", w->first, w->second);
  return s;
}

}  // namespace

// --clusters: the classifier alone on labelled cluster data.
int ScoreClusters(const legd::perception::LegClassifierInterface& classifier,
                  const std::string& detector, const legd::v1::PerceptionConfig& perception,
                  bool json) {
  legd::eval::ClusterData data;
  data.positive_bags = absl::GetFlag(FLAGS_clusters);
  data.negative_bags = absl::GetFlag(FLAGS_negatives);
  data.negative_topics = absl::GetFlag(FLAGS_negative_topics);
  data.max_range_m = absl::GetFlag(FLAGS_max_range_m);
  data.match_radius_m = absl::GetFlag(FLAGS_match_radius_m);
  if (data.negative_topics.empty())
    return Fail(absl::InvalidArgumentError("--negative_topics: none given"), 2);
  if (!(data.max_range_m > 0) || !(data.match_radius_m > 0)) {
    return Fail(absl::InvalidArgumentError("--max_range_m and --match_radius_m must be positive"),
                2);
  }
  auto r = legd::eval::EvaluateOnClusters(
      data, classifier, perception,
      [](const std::string& line) { std::cerr << "legd-eval: " << line << "\n"; });
  if (!r.ok()) return Fail(r.status());
  const auto& e = r->scores;
  if (json) {
    nlohmann::json j = {{"detector", detector},
                        {"auc", e.roc_auc},
                        {"tpr_at_fpr_0.01", e.tpr_at_1pct},
                        {"tpr_at_fpr_0.05", e.tpr_at_5pct},
                        {"tpr", e.decision_tpr},
                        {"fpr", e.decision_fpr},
                        {"positives", r->positives},
                        {"negatives", r->negatives}};
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << absl::StrFormat(
                   "clusters  %d legs (of %d labels in %d scans), %d clutter clusters\n",
                   r->positives, r->labels, r->scans, r->negatives)
            << absl::StrFormat("detector  %s\n", detector)
            << absl::StrFormat(
                   "ROC AUC %.3f | TPR at 1 %% FPR %.1f %% | at 5 %% FPR %.1f %% | at its decision "
                   "TPR %.1f %%, FPR %.1f %%\n",
                   e.roc_auc, 100 * e.tpr_at_1pct, 100 * e.tpr_at_5pct, 100 * e.decision_tpr,
                   100 * e.decision_fpr);
  return 0;
}

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "legd-eval: CLEAR MOT (MOTA, MOTP, misses, false positives, ID switches) of a leg\n"
      "detector with legd's tracker on an annotated bag.");
  absl::ParseCommandLine(argc, argv);
  std::string detector = absl::GetFlag(FLAGS_detector);
  const std::string cfg_path = absl::GetFlag(FLAGS_config);
  // A config's classifier is honoured as written unless --detector says
  // otherwise (it used to be replaced by the default silently).
  const bool classifier_from_config = detector.empty() && !cfg_path.empty();
  if (detector.empty()) detector = "default";
  auto kind = legd::perception::ClassifierKindFromName(detector);
  if (!kind.ok())
    return Fail(absl::InvalidArgumentError(absl::StrCat("--detector: ", kind.status().message())),
                2);
  const std::string dataset = absl::GetFlag(FLAGS_dataset);
  const bool clusters = !absl::GetFlag(FLAGS_clusters).empty();
  if (clusters && (!dataset.empty() || absl::GetFlag(FLAGS_follow))) {
    return Fail(absl::InvalidArgumentError(
                    "--clusters scores the classifier alone: no --dataset or --follow"),
                2);
  }
  const bool simulated = absl::StartsWith(dataset, "sim://");
  absl::StatusOr<legd::bag::BagUri> uri;
  absl::StatusOr<legd::sim::SimUri> sim_uri;
  if (clusters) {
    // No dataset to parse.
  } else if (simulated) {
    sim_uri = legd::sim::LoadSimUri(dataset);
    if (!sim_uri.ok()) return Fail(sim_uri.status(), 2);
  } else if (absl::StartsWith(dataset, "mcap://")) {
    // A legd recording: its path, for the checks below (LoadDataset reads it).
    auto recording = legd::eval::ParseRecordingUri(dataset);
    if (!recording.ok())
      return Fail(recording.status(),
                  recording.status().code() == absl::StatusCode::kNotFound ? 1 : 2);
    uri = legd::bag::BagUri{recording->path(), "", 1.0};
  } else {
    uri = legd::bag::ParseBagUri(dataset);
    if (!uri.ok()) return Fail(uri.status(), 2);
  }

  // How the dataset is scored, settled before a long bag is read.
  absl::StatusOr<legd::evaluation::BenchmarkProtocol> protocol;
  if (!clusters && !absl::GetFlag(FLAGS_follow)) {
    std::error_code no_access;
    if (!simulated && !absl::StartsWith(dataset, "mcap://") &&
        !std::filesystem::exists(uri->path, no_access)) {
      return Fail(absl::NotFoundError(absl::StrCat("no bag at ", uri->path)));
    }
    auto choice = ScoringChoiceFromFlags();
    if (!choice.ok()) return Fail(choice.status(), 2);
    protocol = legd::evaluation::ResolveProtocol(simulated ? dataset : uri->path,
                                                 absl::GetFlag(FLAGS_protocol), *choice,
                                                 /*refuse_unknown=*/true);
    if (!protocol.ok()) return Fail(protocol.status(), 2);
  }

  auto config = legd::config::BuildDaemonConfig(
      cfg_path.empty() ? std::nullopt : std::optional(cfg_path), {});
  if (!config.ok()) return Fail(config.status(), 2);
  auto perception = config->perception();
  auto& classifier_config = *perception.mutable_classifier();
  const std::string models_dir = absl::GetFlag(FLAGS_models_dir);
  if (classifier_from_config) {
    *kind = classifier_config.kind();
    detector = legd::perception::ClassifierName(*kind);
  } else {
    classifier_config.set_kind(*kind);
    classifier_config.clear_model_path();
  }
  // --models_dir stands in for the models built in, never for a model the
  // config names.
  if (!models_dir.empty() && legd::perception::ClassifierNeedsModel(*kind) &&
      classifier_config.model_path().empty()) {
    classifier_config.set_model_path(models_dir + "/" + detector + ".legmodel");
  }
  auto classifier = legd::model_store::LoadLegClassifier(classifier_config);
  if (!classifier.ok()) return Fail(classifier.status());
  if (clusters) return ScoreClusters(**classifier, detector, perception, absl::GetFlag(FLAGS_json));

  if (absl::GetFlag(FLAGS_follow)) {
    if (!simulated) return Fail(absl::InvalidArgumentError("--follow needs a sim:// dataset"), 2);
    std::vector<uint32_t> seeds = {sim_uri->seed};
    if (!absl::GetFlag(FLAGS_seeds).empty()) {
      auto parsed = ParseSeeds(absl::GetFlag(FLAGS_seeds));
      if (!parsed.ok()) return Fail(parsed.status(), 2);
      seeds = *parsed;
    }
    *config->mutable_perception() = perception;
    return Follow(*sim_uri, *config, seeds, absl::GetFlag(FLAGS_json));
  }

  if (!absl::GetFlag(FLAGS_json)) {
    std::cerr << (simulated
                      ? absl::StrCat("legd-eval: simulating ", sim_uri->scenario_name, " (seed ",
                                     sim_uri->seed, ", ", sim_uri->duration_s, " s)\n")
                      : absl::StrCat("legd-eval: reading ", uri->path, "\n"));
  }
  auto ds = legd::eval::LoadDataset(dataset);
  if (!ds.ok()) return Fail(ds.status());
  auto r =
      legd::eval::Evaluate(*ds, std::move(*classifier), perception, config->tracker(), *protocol,
                           absl::GetFlag(FLAGS_first_frame), absl::GetFlag(FLAGS_frames),
                           absl::GetFlag(FLAGS_trace) ? &std::cerr : nullptr);
  if (!r.ok()) return Fail(r.status(), 2);

  const auto& m = r->mot;
  const double T = protocol->conventions.threshold;
  const double mota = protocol->ignore_false_positives() ? NAN : m.mota();
  if (absl::GetFlag(FLAGS_json)) {
    nlohmann::json j;
    j["dataset"] = ds->path;
    j["detector"] = detector;
    j["protocol"] = protocol->name;
    j["annotated"] = protocol->ignore_false_positives() ? "target" : "all";
    if (const auto& w = protocol->bearing_window_deg) {
      j["bearing_window_deg"] = {w->first, w->second};
    } else {
      j["bearing_window_deg"] = nullptr;
    }
    j["scoring_from"] = protocol->chosen_by;
    j["threshold_m"] = T;
    j["frames"] = r->frames;
    j["gt"] = m.ground_truth;
    j["matches"] = m.detections();
    j["misses"] = m.misses;
    j["false_positives"] =
        protocol->ignore_false_positives() ? nlohmann::json() : nlohmann::json(m.false_positives);
    j["id_switches"] = m.switches;
    j["fragmentations"] = m.fragmentations;
    j["mota"] = std::isfinite(mota) ? nlohmann::json(mota) : nlohmann::json();
    j["motp_m"] = std::isfinite(m.motp()) ? nlohmann::json(m.motp()) : nlohmann::json();
    j["motp_percent_of_threshold"] =
        std::isfinite(m.motp()) ? nlohmann::json(100 * m.motp() / T) : nlohmann::json();
    j["median_ms_per_scan"] = r->median_ms_per_scan;
    j["mean_ms_per_scan"] = r->mean_ms_per_scan;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::cout << absl::StrFormat(
      "dataset   %s (%d scans, %d annotated people, odometry %s)\n"
      "detector  %s, protocol %s, T = %.2f m\n"
      "scored    %s (%s)\n"
      "ID switches %d | misses %d | false positives %s | matches %d of %d\n"
      "MOTA %s | MOTP %.3f m (%.1f %% of T) | fragmentations %d\n"
      "per scan  median %.3f ms, mean %.3f ms (detection + tracking)\n",
      ds->path, r->frames, m.ground_truth, ds->has_odometry ? "yes" : "no", detector,
      protocol->name, T, DescribeScoring(*protocol), protocol->chosen_by, m.switches, m.misses,
      protocol->ignore_false_positives() ? std::string("n/a (only the target is annotated)")
                                         : std::to_string(m.false_positives),
      m.detections(), m.ground_truth,
      std::isfinite(mota) ? absl::StrFormat("%.1f %%", 100 * mota) : std::string("n/a"), m.motp(),
      100 * m.motp() / T, m.fragmentations, r->median_ms_per_scan, r->mean_ms_per_scan);
  return 0;
}
