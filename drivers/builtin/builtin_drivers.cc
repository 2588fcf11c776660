#include "drivers/builtin/builtin_drivers.h"

#include <functional>
#include <initializer_list>

#include "base/status_macros.h"
#include "drivers/bag/bag_replay_source.h"
#include "drivers/hokuyo/hokuyo_source.h"
#include "drivers/ingest/ingest_source.h"
#include "drivers/mcap/mcap_replay_source.h"
#include "drivers/r2000/r2000_source.h"
#include "drivers/roboclaw/roboclaw_motors.h"
#include "drivers/sick/sick_source.h"
#include "sim/sim_source.h"

namespace legd::builtin {
namespace {

template <typename Registry>
absl::Status RegisterAll(Registry* registry,
                         std::initializer_list<absl::Status (*)(Registry*)> kinds) {
  for (auto register_kind : kinds) {
    RETURN_IF_ERROR(register_kind(registry));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status RegisterBuiltinSources(source::SourceRegistry* registry) {
  return RegisterAll<source::SourceRegistry>(
      registry,
      {
          sim::RegisterSimSource,           // sim://
          r2000::RegisterR2000Sources,      // r2000://, capture://
          sick::RegisterSickSource,         // sick://
          hokuyo::RegisterHokuyoSource,     // hokuyo://
          bag::RegisterBagSource,           // bag://
          mcap_replay::RegisterMcapSource,  // mcap://
          ingest::RegisterIngestSource,     // ingest://
      });
}

absl::Status ParseBuiltinSourceUri(const std::string& uri, v1::SourceConfig* source) {
  source::SourceRegistry kinds;
  RETURN_IF_ERROR(RegisterBuiltinSources(&kinds));
  return kinds.ParseUri(uri, source);
}

absl::Status RegisterBuiltinMotors(motors::MotorRegistry* registry) {
  return RegisterAll<motors::MotorRegistry>(registry,
                                            {
                                                motors::RegisterGenericMotors,  // auto, sim, none
                                                roboclaw::RegisterRoboClawMotors,  // roboclaw://
                                            });
}

absl::Status ParseBuiltinMotorUri(const std::string& uri, v1::MotorsConfig* motors) {
  motors::MotorRegistry kinds;
  RETURN_IF_ERROR(RegisterBuiltinMotors(&kinds));
  return kinds.ParseUri(uri, motors);
}

}  // namespace legd::builtin
