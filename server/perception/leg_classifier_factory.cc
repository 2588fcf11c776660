#include "server/perception/leg_classifier_factory.h"

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "server/perception/geometric_classifier.h"
#include "server/perception/svdd/svdd_classifier.h"

namespace legd::perception {
namespace {

v1::ModelKind ModelKindFor(v1::ClassifierKind kind) {
  switch (kind) {
    case v1::CLASSIFIER_KIND_SVDD:
      return v1::MODEL_KIND_SVDD;
    case v1::CLASSIFIER_KIND_DWSVDD:
      return v1::MODEL_KIND_DWSVDD;
    case v1::CLASSIFIER_KIND_DEFAULT:
      return v1::MODEL_KIND_DEFAULT;
    default:
      return v1::MODEL_KIND_UNSPECIFIED;
  }
}

constexpr std::pair<const char*, v1::ClassifierKind> kNames[] = {
    {"geometric", v1::CLASSIFIER_KIND_GEOMETRIC},
    {"svdd", v1::CLASSIFIER_KIND_SVDD},
    {"dwsvdd", v1::CLASSIFIER_KIND_DWSVDD},
    {"default", v1::CLASSIFIER_KIND_DEFAULT}};

}  // namespace

bool ClassifierNeedsModel(v1::ClassifierKind kind) { return kind != v1::CLASSIFIER_KIND_GEOMETRIC; }

absl::StatusOr<v1::ClassifierKind> ClassifierKindFromName(absl::string_view name) {
  for (const auto& [n, kind] : kNames) {
    if (name == n) return kind;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown classifier '", name, "' (want geometric, svdd, dwsvdd or default)"));
}

std::string ClassifierName(v1::ClassifierKind kind) {
  for (const auto& [n, k] : kNames) {
    if (k == kind) return n;
  }
  return "unspecified";
}

absl::StatusOr<std::unique_ptr<LegClassifierInterface>> CreateLegClassifier(
    const v1::ClassifierConfig& config, const v1::LegModel* model) {
  if (!ClassifierNeedsModel(config.kind()))
    return std::make_unique<GeometricClassifier>(config.geometric());
  const v1::ModelKind want = ModelKindFor(config.kind());
  if (want == v1::MODEL_KIND_UNSPECIFIED) {
    return absl::InvalidArgumentError("classifier kind unspecified");
  }
  if (model == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat(v1::ClassifierKind_Name(config.kind()), " needs a model file"));
  }
  if (model->kind() != want) {
    return absl::InvalidArgumentError(
        absl::StrCat("classifier ", v1::ClassifierKind_Name(config.kind()),
                     " given a model of kind ", v1::ModelKind_Name(model->kind())));
  }
  ASSIGN_OR_RETURN(auto c, SvddClassifier::Create(*model, config.score_threshold()));
  return std::unique_ptr<LegClassifierInterface>(std::move(c));
}

}  // namespace legd::perception
