#include "drivers/source/source_registry.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace legd {

absl::Status SourceRegistry::Register(SourceKind kind) {
  const v1::SourceConfig::LidarCase config_case = kind.config_case;
  const std::string scheme = kind.scheme;
  if (config_case == v1::SourceConfig::LIDAR_NOT_SET || !scheme_of_.emplace(config_case, scheme).second) {
    return absl::AlreadyExistsError(absl::StrCat("source scheme '", scheme, "://': its config case is taken"));
  }
  std::string form = kind.form;
  if (absl::Status s = kinds_.Register(scheme, std::move(form), std::move(kind)); !s.ok()) {
    scheme_of_.erase(config_case);
    return absl::AlreadyExistsError(absl::StrCat("source scheme '", scheme, "://' registered twice"));
  }
  return absl::OkStatus();
}

absl::Status SourceRegistry::ParseUri(const std::string& uri, v1::SourceConfig* config) const {
  config->clear_lidar();
  if (uri.empty() || uri == "none") return absl::OkStatus();
  auto parsed = ParseSourceUri(uri);
  if (!parsed.ok()) return parsed.status();
  const SourceKind* kind = kinds_.Find(parsed->scheme);
  if (kind == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("unsupported scheme '", parsed->scheme, "://' (want ",
                                                   absl::StrJoin(Forms(), ", "), " or none)"));
  }
  return kind->parse(*parsed, config);
}

absl::StatusOr<std::unique_ptr<ScanSourceInterface>> SourceRegistry::Create(const v1::SourceConfig& config,
                                                                            SourceContext context) const {
  if (config.lidar_case() == v1::SourceConfig::LIDAR_NOT_SET) return std::unique_ptr<ScanSourceInterface>();
  const auto scheme = scheme_of_.find(config.lidar_case());
  if (scheme == scheme_of_.end()) {
    return absl::InvalidArgumentError(absl::StrCat("source: no source kind for config case ", config.lidar_case()));
  }
  return kinds_.Find(scheme->second)->create(config, std::move(context));
}

}  // namespace legd
