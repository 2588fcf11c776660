#include "bench/bench_models.h"

#include <cstdlib>
#include <iostream>
#include <memory>

#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "server/perception/leg_classifier_factory.h"

namespace legd::bench {

std::string EnvOr(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : fallback;
}

v1::PerceptionConfig DefaultPerception() {
  v1::DaemonConfig c;
  MaterializeDefaults(&c);
  return c.perception();
}

const std::vector<std::pair<std::string, const perception::LegClassifierInterface*>>&
ShippedClassifiers() {
  static const auto* all = [] {
    auto* out =
        new std::vector<std::pair<std::string, const perception::LegClassifierInterface*>>();
    const std::string dir = EnvOr("LEGD_MODELS_DIR", "models");
    for (const char* name : {"geometric", "svdd", "dwsvdd", "default"}) {
      auto cfg = DefaultPerception().classifier();
      cfg.set_kind(*perception::ClassifierKindFromName(name));
      cfg.set_model_path(dir + "/" + name + ".legmodel");
      auto clf = model_store::LoadLegClassifier(cfg);
      if (!clf.ok()) {
        std::cerr << "legd-bench: " << clf.status().message() << "\n";
        std::exit(1);
      }
      out->emplace_back(name, clf->release());  // lives as long as the process
    }
    return out;
  }();
  return *all;
}

}  // namespace legd::bench
