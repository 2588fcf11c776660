#include "tools/eval/dataset_loader.h"

#include "absl/strings/match.h"
#include "sim/sim_uri.h"
#include "tools/eval/sim_dataset.h"

namespace legd::eval {

absl::StatusOr<drivers::AnnotatedDataset> LoadDataset(const std::string& uri) {
  if (absl::StartsWith(uri, "sim://")) {
    auto sim = sim::LoadSimUri(uri);
    if (!sim.ok()) return sim.status();
    return SimulateDataset(*sim);
  }
  auto bag = drivers::ParseBagUri(uri);
  if (!bag.ok()) return bag.status();
  return drivers::LoadAnnotatedBag(bag->path, bag->topic);
}

}  // namespace legd::eval
