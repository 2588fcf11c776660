// legd-train: trains the leg classifiers from the labelled leg_tracker bags,
// picks hyper-parameters by leave-one-bag-out cross-validation, writes the
// models and prints a side-by-side report of geometric, svdd, dwsvdd and default.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/time/clock.h"
#include "base/status_macros.h"
#include "legd/v1/config.pb.h"
#include "legd/version.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "server/perception/geometric_classifier.h"
#include "server/perception/leg_classifier_factory.h"
#include "server/perception/svdd/svdd_classifier.h"
#include "tools/eval/dataset_loader.h"
#include "tools/train/augmentation.h"
#include "tools/train/cross_validation.h"
#include "tools/train/labelled_clusters.h"
#include "tools/train/model_adaptation.h"
#include "tools/train/scan_odometry.h"
#include "tools/train/self_labeller.h"
#include "tools/train/svdd_trainer.h"

ABSL_FLAG(std::string, data_dir, "",
          "Shared data folder (default: $LEGD_DATA_DIR or ../shared/data)");
ABSL_FLAG(std::string, output_dir, "models", "Where the .legmodel files are written");
ABSL_FLAG(std::string, positive_bags,
          "positive_1_extracted,positive_2_extracted,positive_3_extracted,positive_4_extracted,"
          "positive_6_extracted,positive_7_extracted",
          "Labelled bags under leg_tracker/ (names without .bag), one CV group each");
ABSL_FLAG(std::string, negative_bag, "negative_2", "People-free bag under leg_tracker/");
ABSL_FLAG(double, max_range_m, 5.0,
          "Negatives farther than this are dropped (every labelled leg lies within 5 m)");
ABSL_FLAG(int, max_negatives, 2000, "Outliers per training run (seeded subsample)");
ABSL_FLAG(uint64_t, seed, 1, "Seed for every random choice");
ABSL_FLAG(std::string, grid, "full", "full | quick (one setting per classifier, for tests)");
ABSL_FLAG(std::string, report_file, "", "Also write the report as Markdown here");
ABSL_FLAG(
    std::string, default_features, "shape",
    "Feature set of the default model: shape (independent of the laser's resolution and the range) "
    "or rich (the Arras / leg_tracker set, as the models before it)");
ABSL_FLAG(
    int, augment_copies, 0,
    "The default model also learns from this many copies of every labelled cluster re-sampled as "
    "sparser lasers at other ranges see it (0.5-9 m, 0.08-0.6 degree beams, 5-20 mm noise; "
    "held-out scores stay on the real clusters). 0 (the shipped model): none; docs/accuracy.md "
    "has what it gains and costs");
ABSL_FLAG(bool, augment_negatives, true,
          "--augment_copies also re-samples the clutter clusters (else only the legs)");
ABSL_FLAG(bool, shadow_filter, false,
          "Train on scans with veiling returns removed (perception.shadow_filter, default "
          "settings): for a "
          "daemon that runs with the filter on");

ABSL_FLAG(std::vector<std::string>, adapt, {},
          "Learn a new laser: recordings (bag://PATH[?topic=], a bare bag path, "
          "sim://SCENARIO[?...]), comma "
          "separated, that label themselves (legs of tracked walkers, clusters on what stays "
          "occupied); the "
          "default model is retrained on the shipped set plus those and written to --adapt_output. "
          "Only that "
          "model is trained");
ABSL_FLAG(std::string, adapt_base_model, "",
          "--adapt: the model that labels the recordings and whose settings the retraining keeps "
          "(empty: the "
          "built-in default)");
ABSL_FLAG(std::string, adapt_output, "adapted.legmodel",
          "--adapt: where the adapted model is written");
ABSL_FLAG(double, adapt_share, 1.0,
          "--adapt: use the first share (0-1] of each recording's scans (e.g. 0.5: the first half, "
          "to score on "
          "the second)");
ABSL_FLAG(int, adapt_max_legs, 8000,
          "--adapt: at most this many of the recordings' legs join the training set (a seeded "
          "draw; memory grows "
          "with the square of the legs, about 1.1 GB at 8000 with the shipped 1852, and fewer legs "
          "measured worse)");
ABSL_FLAG(int, adapt_max_clutter, 40000,
          "--adapt: at most this many of the recordings' clutter clusters join the pool the "
          "training draws its "
          "2000 outliers from");
ABSL_FLAG(double, adapt_holdout, 0.3,
          "--adapt: the last share [0, 1) of the scans used is held out of training and scores the "
          "models");

namespace {

using legd::train::Evaluation;
using legd::train::SvddTrainOptions;
namespace p = legd::perception;

struct Candidate {
  SvddTrainOptions options;
  std::string label;
};

std::vector<Candidate> Grid(legd::v1::ModelKind kind, p::FeatureSet default_set, bool quick,
                            uint64_t seed, int max_neg) {
  const auto set = kind == legd::v1::MODEL_KIND_DEFAULT ? default_set : p::FeatureSet::kPaper;
  const double dims = static_cast<double>(p::FeatureNames(set).size());
  std::vector<double> nus = {0.05, 0.1, 0.2}, gs = {0.3, 1.0, 3.0};
  std::vector<int> ks = {5, 15};
  if (quick) {
    nus = {0.1};
    gs = {1.0};
    ks = {10};
  }
  if (kind == legd::v1::MODEL_KIND_SVDD) ks = {10};
  std::vector<Candidate> out;
  for (double nu : nus) {
    for (double g : gs) {
      for (int k : ks) {
        Candidate c;
        c.options.kind = kind;
        c.options.feature_set = set;
        c.options.nu = nu;
        c.options.gamma = g / dims;
        c.options.knn_k = k;
        c.options.seed = seed;
        c.options.max_negatives = max_neg;
        c.label = kind == legd::v1::MODEL_KIND_SVDD
                      ? absl::StrFormat("nu=%.2f gamma=%.3f", nu, g / dims)
                      : absl::StrFormat("nu=%.2f gamma=%.3f k=%d", nu, g / dims, k);
        out.push_back(c);
      }
    }
  }
  return out;
}

// "AUC | TPR @ 1 % | TPR @ 5 % | TPR / FPR at its decision", the report's figures.
std::string Figures(const Evaluation& e) {
  return absl::StrFormat("%.3f | %5.1f %% | %5.1f %% | %5.1f %% / %5.1f %%", e.roc_auc,
                         100 * e.tpr_at_1pct, 100 * e.tpr_at_5pct, 100 * e.decision_tpr,
                         100 * e.decision_fpr);
}

std::string Row(const std::string& name, const Evaluation& e, const std::string& params) {
  return absl::StrFormat("| %-9s | %s | %s |", name, Figures(e), params);
}

int Fail(const absl::Status& s) {
  std::cerr << "legd-train: " << s.message() << "\n";
  return 1;
}

void Append(std::vector<legd::train::LabelledCluster>* to,
            std::vector<legd::train::LabelledCluster>* from) {
  to->insert(to->end(), std::make_move_iterator(from->begin()),
             std::make_move_iterator(from->end()));
}

// A recording without odometry: the laser's motion from its scans, unless
// they match too rarely to trust (a sparse scene), when the labels do
// without a fixed frame.
void PlaceScans(const std::string& source, std::vector<legd::ScanFrame>* frames,
                legd::train::SelfLabelOptions* options) {
  legd::train::ScanOdometry odometry;
  std::vector<legd::Rigid2> poses;
  for (const auto& f : *frames) poses.push_back(odometry.Add(f.scan));
  constexpr double kMaxFailedShare = 0.05;
  const bool placed = odometry.failed_matches() <= kMaxFailedShare * odometry.scans();
  std::cout << absl::StrFormat(
      "adapt: %s has no odometry: %d of %d scans failed to match their keyframe%s\n", source,
      odometry.failed_matches(), odometry.scans(),
      placed ? "; the laser's motion is estimated from its scans"
             : absl::StrFormat(" (over %.0f %%: too few returns to place them); labelling "
                               "without a fixed frame, from the tracker alone (weaker labels)",
                               100 * kMaxFailedShare));
  options->fixed_frame = placed;
  if (!placed) return;
  for (size_t i = 0; i < frames->size(); ++i) (*frames)[i].sensor_pose = poses[i];
}

// --adapt: label the recordings with the base model, retrain, compare, write.
int Adapt(const std::vector<legd::train::LabelledCluster>& positives,
          const std::vector<legd::train::LabelledCluster>& negatives,
          const std::vector<std::string>& files, const legd::v1::DaemonConfig& defaults,
          const legd::v1::PerceptionConfig& perception) {
  const std::string base_path = absl::GetFlag(FLAGS_adapt_base_model);
  auto base = base_path.empty()
                  ? legd::model_store::BuiltInLegModel(legd::v1::CLASSIFIER_KIND_DEFAULT)
                  : legd::model_store::ReadLegModelFile(base_path);
  if (!base.ok()) return Fail(base.status());
  legd::v1::ClassifierConfig classifier_config = perception.classifier();
  classifier_config.set_kind(legd::v1::CLASSIFIER_KIND_DEFAULT);
  const double share = absl::GetFlag(FLAGS_adapt_share);
  legd::train::SelfLabels labels;
  int index = 0;
  for (const std::string& source : absl::GetFlag(FLAGS_adapt)) {
    std::cout << "adapt: reading " << source << "\n" << std::flush;
    auto ds = legd::eval::LoadDataset(source);
    if (!ds.ok()) return Fail(ds.status());
    const size_t used = static_cast<size_t>(std::ceil(share * ds->frames.size()));
    ds->frames.resize(std::min(used, ds->frames.size()));
    legd::train::SelfLabelOptions options;
    options.holdout_share = absl::GetFlag(FLAGS_adapt_holdout);
    options.group = 1000 + index++;
    if (!ds->has_odometry) PlaceScans(source, &ds->frames, &options);
    auto classifier = legd::perception::CreateLegClassifier(classifier_config, &*base);
    if (!classifier.ok()) return Fail(classifier.status());
    auto got = legd::train::SelfLabel(ds->frames, perception, defaults.tracker(),
                                      std::move(*classifier), options);
    if (!got.ok())
      return Fail(
          absl::Status(got.status().code(), absl::StrCat(source, ": ", got.status().message())));
    const auto& st = got->stats;
    std::cout << absl::StrFormat(
        "adapt: %s: %d scans, %d tracked people, %d walkers: %d legs, %d clutter clusters "
        "(%d and %d of them held out)\n",
        source, st.scans, st.people, st.walkers, st.positives, st.negatives,
        got->held_out_positives.size(), got->held_out_negatives.size());
    if (st.annotated) {
      std::cout << absl::StrFormat(
          "adapt: %s: against its annotations (never read by the labelling): %d of %d legs within "
          "%.2f m of an "
          "annotated person, %d of %d clutter clusters within %.2f m of one\n",
          source, st.positives_near_truth, st.positives, options.leg_radius_m,
          st.negatives_near_truth, st.negatives, options.person_clearance_m);
    }
    Append(&labels.positives, &got->positives);
    Append(&labels.negatives, &got->negatives);
    Append(&labels.held_out_positives, &got->held_out_positives);
    Append(&labels.held_out_negatives, &got->held_out_negatives);
  }
  const size_t legs = labels.positives.size(), clutter = labels.negatives.size();
  legd::train::ThinLabels(&labels, static_cast<size_t>(absl::GetFlag(FLAGS_adapt_max_legs)),
                          static_cast<size_t>(absl::GetFlag(FLAGS_adapt_max_clutter)),
                          absl::GetFlag(FLAGS_seed));
  std::cout << absl::StrFormat(
                   "adapt: retraining on the shipped set plus %d of %d legs and %d of %d clutter "
                   "clusters, "
                   "then leave-one-bag-out twice\n",
                   labels.positives.size(), legs, labels.negatives.size(), clutter)
            << std::flush;
  auto r = legd::train::AdaptModel(*base, positives, negatives, labels);
  if (!r.ok()) return Fail(r.status());
  auto* s = r->model.mutable_summary();
  s->set_tool_version(absl::StrCat("legd-train ", legd::kVersion));
  s->set_cv_roc_auc(r->shipped_after.roc_auc);
  for (const auto& f : files) s->add_training_files(f);
  for (const auto& f : absl::GetFlag(FLAGS_adapt))
    s->add_training_files(absl::StrCat("adapt: ", f));
  const std::string header =
      "| model | scored on | ROC AUC | TPR @ 1 % FPR | TPR @ 5 % FPR | TPR / FPR at own decision "
      "|\n"
      "|---|---|---|---|---|---|";
  const auto row = [](const std::string& model, const std::string& on, const Evaluation& e) {
    return absl::StrFormat("| %s | %s | %s |", model, on, Figures(e));
  };
  std::vector<std::string> rows;
  const std::string held = absl::StrFormat(
      "recordings' last %.0f %% (%d legs, %d clutter)", 100 * absl::GetFlag(FLAGS_adapt_holdout),
      labels.held_out_positives.size(), labels.held_out_negatives.size());
  if (!labels.held_out_positives.empty() && !labels.held_out_negatives.empty()) {
    rows.push_back(row("base", held, r->held_out_before));
    rows.push_back(row("adapted", held, r->held_out_after));
  }
  rows.push_back(row("base", "shipped set, leave-one-bag-out", r->shipped_before));
  rows.push_back(row("adapted", "shipped set, leave-one-bag-out", r->shipped_after));
  const std::string table = absl::StrCat(header, "\n", absl::StrJoin(rows, "\n"), "\n");
  std::cout << "\n" << table;
  const std::string out = absl::GetFlag(FLAGS_adapt_output);
  if (auto w = legd::model_store::WriteLegModelFile(out, r->model); !w.ok()) return Fail(w);
  std::cout << absl::StrFormat(
      "wrote %s (%d support vectors, %d in the base model%s); run it with legd "
      "--model_path=%s\n",
      out, r->model.support_vectors_size(), base->support_vectors_size(),
      s->smo_converged() ? "" : "; the solver did NOT converge", out);
  if (const std::string rf = absl::GetFlag(FLAGS_report_file); !rf.empty())
    std::ofstream(rf) << table;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "legd-train: train the leg classifiers from labelled leg_tracker bags and report\n"
      "leave-one-bag-out ROC AUC for geometric, svdd, dwsvdd and default.");
  absl::ParseCommandLine(argc, argv);
  std::string data = absl::GetFlag(FLAGS_data_dir);
  if (data.empty())
    data = std::getenv("LEGD_DATA_DIR") ? std::getenv("LEGD_DATA_DIR") : "../shared/data";
  const bool quick = absl::GetFlag(FLAGS_grid) == "quick";
  const std::string feature_flag = absl::GetFlag(FLAGS_default_features);
  if (feature_flag != "shape" && feature_flag != "rich") {
    std::cerr << "legd-train: --default_features must be shape or rich\n";
    return 2;
  }
  const p::FeatureSet default_set =
      feature_flag == "shape" ? p::FeatureSet::kShape : p::FeatureSet::kRich;
  if (absl::GetFlag(FLAGS_augment_copies) < 0 || absl::GetFlag(FLAGS_augment_copies) > 20) {
    std::cerr << "legd-train: --augment_copies must be 0..20\n";
    return 2;
  }
  if (!quick && absl::GetFlag(FLAGS_grid) != "full") {
    std::cerr << "legd-train: --grid must be full or quick\n";
    return 2;
  }
  const double share = absl::GetFlag(FLAGS_adapt_share),
               holdout = absl::GetFlag(FLAGS_adapt_holdout);
  if (!(share > 0 && share <= 1) || !(holdout >= 0 && holdout < 1) ||
      absl::GetFlag(FLAGS_adapt_max_legs) < 1 || absl::GetFlag(FLAGS_adapt_max_clutter) < 1) {
    std::cerr << "legd-train: --adapt_share must be in (0, 1], --adapt_holdout in [0, 1), "
                 "--adapt_max_legs and "
                 "--adapt_max_clutter at least 1\n";
    return 2;
  }
  const uint64_t seed = absl::GetFlag(FLAGS_seed);
  const absl::Time start = absl::Now();

  // The segmentation leg_tracker used to make the labels; the shadow filter
  // as the daemon that uses the models will run it.
  legd::v1::DaemonConfig defaults;
  legd::MaterializeDefaults(&defaults);
  legd::v1::PerceptionConfig perception = defaults.perception();
  perception.mutable_shadow_filter()->set_enabled(absl::GetFlag(FLAGS_shadow_filter));

  std::vector<legd::train::LabelledCluster> positives, negatives;
  std::vector<std::string> files;
  int group = 0;
  for (const auto& name :
       absl::StrSplit(absl::GetFlag(FLAGS_positive_bags), ',', absl::SkipEmpty())) {
    const std::string path = absl::StrCat(data, "/leg_tracker/", name, ".bag");
    legd::train::PositiveBagStats st;
    auto got = legd::train::LoadPositiveBag(path, group++, perception, 0.1, &st);
    if (!got.ok()) return Fail(got.status());
    std::cout << absl::StrFormat("positives: %s: %d scans, %d/%d labels matched\n", name, st.scans,
                                 st.matched, st.labels);
    positives.insert(positives.end(), got->begin(), got->end());
    files.push_back(absl::StrCat("leg_tracker/", name, ".bag"));
  }
  const std::string neg_path =
      absl::StrCat(data, "/leg_tracker/", absl::GetFlag(FLAGS_negative_bag), ".bag");
  auto neg = legd::train::LoadNegativeBag(neg_path, {"/left_scan", "/right_scan", "/rear_scan"}, 0,
                                          perception, absl::GetFlag(FLAGS_max_range_m));
  if (!neg.ok()) return Fail(neg.status());
  negatives = std::move(*neg);
  files.push_back(absl::StrCat("leg_tracker/", absl::GetFlag(FLAGS_negative_bag), ".bag"));
  std::cout << absl::StrFormat("negatives: %d clusters within %.1f m on 3 lasers\n",
                               negatives.size(), absl::GetFlag(FLAGS_max_range_m));
  if (positives.empty()) return Fail(absl::InvalidArgumentError("no positives"));

  if (!absl::GetFlag(FLAGS_adapt).empty())
    return Adapt(positives, negatives, files, defaults, perception);

  const auto folds = legd::train::MakeFolds(positives, negatives);
  // The default model's training data: the real clusters and their
  // re-sampled copies (the paper's models stay as the paper trains them).
  legd::train::AugmentOptions augment;
  augment.copies = absl::GetFlag(FLAGS_augment_copies);
  augment.seed = seed;
  legd::train::AugmentStats pos_stats, neg_stats;
  const auto augmented_pos =
      legd::train::Augment(positives, augment, perception.segmentation(), &pos_stats);
  legd::train::AugmentOptions augment_neg = augment;
  if (!absl::GetFlag(FLAGS_augment_negatives)) augment_neg.copies = 0;
  const auto augmented_neg =
      legd::train::Augment(negatives, augment_neg, perception.segmentation(), &neg_stats);
  if (augment.copies > 0) {
    std::cout << absl::StrFormat(
        "augmented (default model): %d of %d re-sampled legs and %d of %d clutter clusters kept\n",
        pos_stats.kept, pos_stats.drawn, neg_stats.kept, neg_stats.drawn);
  }
  // Without copies the default model's folds are the others'.
  std::vector<legd::train::Fold> augmented_folds;
  if (!augmented_pos.empty() || !augmented_neg.empty()) {
    augmented_folds = legd::train::MakeFolds(positives, negatives, augmented_pos, augmented_neg);
  }
  const auto& default_folds = augmented_folds.empty() ? folds : augmented_folds;
  std::cout << "cross-validation: " << folds.size() << " folds, each holding out one positive bag "
            << "and one laser of negatives\n";

  std::vector<std::string> rows;
  // geometric: nothing to train.
  {
    legd::v1::GeometricRules rules = defaults.perception().classifier().geometric();
    auto e = legd::train::CrossValidate(
        folds,
        [&](const auto&,
            const auto&) -> absl::StatusOr<std::unique_ptr<p::LegClassifierInterface>> {
          return std::make_unique<p::GeometricClassifier>(rules);
        });
    if (!e.ok()) return Fail(e.status());
    rows.push_back(Row("geometric", *e, "rules: width 0.02-0.25 m, girth <= 0.45 m, >= 3 points"));
  }

  std::vector<double> all_auc;
  for (auto kind :
       {legd::v1::MODEL_KIND_SVDD, legd::v1::MODEL_KIND_DWSVDD, legd::v1::MODEL_KIND_DEFAULT}) {
    const std::string kname = kind == legd::v1::MODEL_KIND_SVDD     ? "svdd"
                              : kind == legd::v1::MODEL_KIND_DWSVDD ? "dwsvdd"
                                                                    : "default";
    const auto grid = Grid(kind, default_set, quick, seed, absl::GetFlag(FLAGS_max_negatives));
    const bool is_default = kind == legd::v1::MODEL_KIND_DEFAULT;
    int best = -1;
    Evaluation best_e;
    for (size_t gi = 0; gi < grid.size(); ++gi) {
      const auto& cand = grid[gi];
      const absl::Time t0 = absl::Now();
      auto e = legd::train::CrossValidate(
          is_default ? default_folds : folds,
          [&](const auto& tp,
              const auto& tn) -> absl::StatusOr<std::unique_ptr<p::LegClassifierInterface>> {
            ASSIGN_OR_RETURN(auto m, legd::train::TrainSvdd(tp, tn, cand.options));
            ASSIGN_OR_RETURN(auto c, p::SvddClassifier::Create(m, 0.5));
            return std::unique_ptr<p::LegClassifierInterface>(std::move(c));
          });
      if (!e.ok()) {
        std::cout << absl::StrFormat("[%s %d/%d] %s: skipped (%s)\n", kname, gi + 1, grid.size(),
                                     cand.label, e.status().message());
        continue;
      }
      std::cout << absl::StrFormat("[%s %d/%d] %s: AUC %.3f (%.1f s)\n", kname, gi + 1, grid.size(),
                                   cand.label, e->roc_auc, absl::ToDoubleSeconds(absl::Now() - t0))
                << std::flush;
      if (best < 0 || e->roc_auc > best_e.roc_auc) {
        best = static_cast<int>(gi);
        best_e = *e;
      }
    }
    if (best < 0) return Fail(absl::InternalError(absl::StrCat(kname, ": every setting failed")));
    // The final model learns from everything with the chosen setting.
    std::vector<p::ClusterFeatures> all_pos, all_neg;
    for (const auto& x : positives) all_pos.push_back(x.features);
    for (const auto& x : negatives) all_neg.push_back(x.features);
    if (is_default) {
      for (const auto& x : augmented_pos) all_pos.push_back(x.features);
      for (const auto& x : augmented_neg) all_neg.push_back(x.features);
    }
    auto model = legd::train::TrainSvdd(all_pos, all_neg, grid[best].options);
    if (!model.ok()) return Fail(model.status());
    auto* s = model->mutable_summary();
    s->set_tool_version(absl::StrCat("legd-train ", legd::kVersion));
    s->set_cv_roc_auc(best_e.roc_auc);
    for (const auto& f : files) s->add_training_files(f);
    const std::string out = absl::StrCat(absl::GetFlag(FLAGS_output_dir), "/", kname, ".legmodel");
    if (auto w = legd::model_store::WriteLegModelFile(out, *model); !w.ok()) return Fail(w);
    std::cout << absl::StrFormat(
        "%s: chose %s; wrote %s (%d support vectors, R^2 %.4f, %d SMO "
        "iterations%s)\n",
        kname, grid[best].label, out, model->support_vectors_size(), model->r_squared(),
        s->smo_iterations(), s->smo_converged() ? "" : ", NOT converged");
    rows.push_back(Row(kname, best_e, grid[best].label));
  }

  const std::string header =
      "| classifier | ROC AUC | TPR @ 1 % FPR | TPR @ 5 % FPR | TPR / FPR at own decision | "
      "chosen setting |\n|---|---|---|---|---|---|";
  const std::string table = absl::StrCat(header, "\n", absl::StrJoin(rows, "\n"), "\n");
  std::cout << "\nleave-one-bag-out results (" << positives.size() << " legs, " << negatives.size()
            << " clutter clusters, means over " << folds.size() << " folds):\n"
            << table;
  std::cout << absl::StrFormat("done in %.1f s\n", absl::ToDoubleSeconds(absl::Now() - start));
  if (const std::string rf = absl::GetFlag(FLAGS_report_file); !rf.empty()) {
    std::ofstream(rf) << table;
  }
  return 0;
}
