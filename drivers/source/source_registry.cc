#include "drivers/source/source_registry.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"

namespace legd::source {

absl::Status SourceRegistry::Register(SourceKind kind) {
  const std::string scheme = kind.scheme;
  const v1::SourceConfig::LidarCase config_case = kind.config_case;
  std::string form = kind.form;
  return kinds_.Register(scheme, config_case, v1::SourceConfig::LIDAR_NOT_SET, std::move(form),
                         std::move(kind));
}

absl::Status SourceRegistry::ParseUri(const std::string& uri, v1::SourceConfig* config) const {
  config->clear_lidar();
  if (uri.empty() || uri == "none") return absl::OkStatus();
  ASSIGN_OR_RETURN(auto parsed, ParseSourceUri(uri));
  const SourceKind* kind = kinds_.Find(parsed.scheme);
  if (kind == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("unsupported scheme '", parsed.scheme,
                                                   "://' (want ", absl::StrJoin(Forms(), ", "),
                                                   " or none)"));
  }
  return kind->parse(parsed, config);
}

absl::StatusOr<std::unique_ptr<ScanSourceInterface>> SourceRegistry::Create(
    const v1::SourceConfig& config, SourceContext context) const {
  if (config.lidar_case() == v1::SourceConfig::LIDAR_NOT_SET)
    return std::unique_ptr<ScanSourceInterface>();
  const SourceKind* kind = kinds_.FindCase(config.lidar_case());
  if (kind == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("source: no source kind for config case ", config.lidar_case()));
  }
  return kind->create(config, std::move(context));
}

}  // namespace legd::source
