#include "drivers/source/source_registry.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace legd {

absl::StatusOr<std::unique_ptr<ScanSourceInterface>> SourceRegistry::Create(const SourceUri& uri,
                                                                            SourceContext context) const {
  const Factory* factory = kinds_.Find(uri.scheme);
  if (factory == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("unsupported scheme '", uri.scheme, "://' (want ",
                                                   absl::StrJoin(Forms(), ", "), " or none)"));
  }
  return (*factory)(uri, std::move(context));
}

}  // namespace legd
