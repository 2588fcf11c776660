#include "sim/sim_source.h"

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "proto/uri_fields.h"
#include "sim/scenario_loader.h"
#include "sim/sim_motors.h"

namespace legd::sim {

absl::StatusOr<std::unique_ptr<SimSource>> SimSource::Create(const SimUri& uri,
                                                             source::SourceContext context) {
  if (uri.scenario.lidar().model() != v1::SIM_LIDAR_MODEL_R2000) {
    return absl::InvalidArgumentError(
        absl::StrCat("sim://", uri.scenario_name, ": lidar.model ",
                     v1::SimLidarModel_Name(uri.scenario.lidar().model()),
                     " is for legd-eval only; the daemon's simulation streams through its R2000 "
                     "emulator and needs "
                     "SIM_LIDAR_MODEL_R2000"));
  }
  std::unique_ptr<SimSource> s(new SimSource());
  // The simulated LiDARs of one robot scan one world.
  const auto make_world = [&uri] { return std::make_shared<SharedWorld>(uri.scenario, uri.seed); };
  std::shared_ptr<SharedWorld> world =
      context.sharing != nullptr
          ? context.sharing->Get<SharedWorld>(
                absl::StrCat("sim://", uri.scenario_name, "?seed=", uri.seed), make_world)
          : make_world();
  s->scene_ =
      std::make_shared<SimScene>(std::move(world), uri.scenario.lidar(), context.sensor_on_base);
  r2000::R2000Emulator::Options eo;
  eo.host = "127.0.0.1";
  eo.http_port = 0;
  eo.scene = s->scene_;
  eo.seed = uri.seed;
  ASSIGN_OR_RETURN(auto emulator, r2000::R2000Emulator::Start(eo));
  s->emulator_ = std::move(emulator);

  r2000::R2000Options ro;
  ro.host = "127.0.0.1";
  ro.http_port = s->emulator_->http_port();
  ro.scan_frequency_hz = uri.scenario.lidar().scan_frequency_hz();
  ro.samples_per_scan = uri.scenario.lidar().samples_per_scan();
  SimScene* scene = s->scene_.get();
  s->source_ = std::make_unique<r2000::R2000Source>(
      ro, std::move(context),
      [scene](ScanFrame* f) {
        // The assembler numbers scans by the packets' scan_number.
        if (auto truth = scene->TruthFor(static_cast<uint16_t>(f->scan.sequence))) {
          f->ground_truth = std::move(truth->people);
          f->annotated = true;
          f->sensor_pose = truth->sensor;
        }
      },
      absl::StrCat("sim://", uri.scenario_name, "?seed=", uri.seed,
                   " (R2000 emulator on 127.0.0.1:", s->emulator_->http_port(), ")"));
  return s;
}

std::unique_ptr<motors::MotorInterface> SimSource::SimulatedMotors() {
  return std::make_unique<SimMotors>(scene_);
}

absl::Status RegisterSimSource(source::SourceRegistry* registry) {
  return registry->Register(source::TypedSourceKind<v1::SimSourceConfig>(
      "sim", "sim://SCENARIO[?seed=N]", v1::SourceConfig::kSim, &v1::SourceConfig::mutable_sim,
      &v1::SourceConfig::sim,
      [](const SourceUri& uri) -> absl::StatusOr<v1::SimSourceConfig> {
        if (uri.path.empty())
          return absl::InvalidArgumentError("sim:// needs a scenario: sim://SCENARIO");
        v1::SimSourceConfig c;
        c.set_scenario(uri.path);
        RETURN_IF_ERROR(SetFieldsFromUriParams("sim", uri.params, {"scenario"}, &c));
        return c;
      },
      [](const v1::SimSourceConfig& c, source::SourceContext context)
          -> absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> {
        SimUri uri;
        uri.scenario_name = c.scenario();
        ASSIGN_OR_RETURN(auto scenario, LoadScenario(c.scenario()));
        uri.scenario = std::move(scenario);
        uri.seed = c.seed();
        ASSIGN_OR_RETURN(auto source, SimSource::Create(uri, std::move(context)));
        return std::unique_ptr<source::ScanSourceInterface>(std::move(source));
      }));
}

}  // namespace legd::sim
