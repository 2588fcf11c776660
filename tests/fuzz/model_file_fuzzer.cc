// libFuzzer target: a leg model file through the decoder and, when it
// decodes, the classifier built from it classifying a few clusters.
//
// The file's CRC-32 stops almost every mutation at the integrity check, so
// an input whose first byte is odd is taken as the payload itself (a
// LegModel after a valid header, as a file with a correct checksum but
// inconsistent content would give): that fuzzes the model checks behind
// the CRC too.

#include <cstdint>

#include "legd/v1/leg_model.pb.h"
#include "legd/v1/perception.pb.h"
#include "server/perception/leg_classifier_factory.h"
#include "server/perception/model_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  absl::StatusOr<legd::v1::LegModel> model;
  if (size > 0 && (data[0] & 1) != 0) {
    legd::v1::LegModel m;
    if (!m.ParseFromArray(data + 1, static_cast<int>(size - 1))) return 0;
    model = m;
  } else {
    model = legd::perception::DecodeLegModel(absl::MakeConstSpan(data, size));
  }
  if (!model.ok()) return 0;
  for (auto kind : {legd::v1::CLASSIFIER_KIND_SVDD, legd::v1::CLASSIFIER_KIND_DWSVDD,
                    legd::v1::CLASSIFIER_KIND_DEFAULT}) {
    legd::v1::ClassifierConfig config;
    config.set_kind(kind);
    auto classifier = legd::perception::CreateLegClassifier(config, &*model);
    if (!classifier.ok()) continue;
    legd::perception::ClusterFeatures f;
    for (double w : {0.0, 0.1, 0.3, 5.0}) {
      f.width_m = w;
      f.girth_m = 2 * w;
      f.num_points = 10;
      (void)(*classifier)->Classify(f);
    }
  }
  return 0;
}
