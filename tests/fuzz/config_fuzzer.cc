// libFuzzer target: a daemon config file (text proto) through the parser,
// the defaults, the schema rules and the cross-field checks.

#include <cstdint>
#include <string>

#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/config/config_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  legd::v1::DaemonConfig config;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (!legd::ParseTextConfig(text, "fuzz", &config).ok()) return 0;
  legd::MaterializeDefaults(&config);
  if (legd::ValidateConfig(config).ok()) (void)legd::config::CheckServerSecurity(config.server());
  return 0;
}
