#include "server/app/sim_source.h"

#include "absl/strings/str_cat.h"

namespace legd {

absl::StatusOr<std::unique_ptr<SimSource>> SimSource::Create(const sim::SimUri& uri, const Clock* clock,
                                                              metrics::Registry* metrics,
                                                              FrameCallback on_frame,
                                                              StateCallback on_state) {
  std::unique_ptr<SimSource> s(new SimSource());
  s->scene_ = std::make_shared<sim::SimScene>(uri.scenario, uri.seed);
  r2000::R2000Emulator::Options eo;
  eo.host = "127.0.0.1";
  eo.http_port = 0;
  eo.scene = s->scene_;
  eo.seed = uri.seed;
  auto emulator = r2000::R2000Emulator::Start(eo);
  if (!emulator.ok()) return emulator.status();
  s->emulator_ = std::move(*emulator);

  r2000::R2000Options ro;
  ro.host = "127.0.0.1";
  ro.http_port = s->emulator_->http_port();
  ro.scan_frequency_hz = uri.scenario.lidar().scan_frequency_hz();
  ro.samples_per_scan = uri.scenario.lidar().samples_per_scan();
  sim::SimScene* scene = s->scene_.get();
  s->source_ = std::make_unique<R2000Source>(
      ro, clock, metrics, std::move(on_frame), std::move(on_state),
      [scene](ScanFrame* f) {
        // The assembler numbers scans by the packets' scan_number.
        if (auto truth = scene->TruthFor(static_cast<uint16_t>(f->scan.sequence))) {
          f->ground_truth = std::move(truth->people);
          f->annotated = true;
          f->sensor_pose = Rigid2{truth->robot.x, truth->robot.y, truth->robot.yaw};
        }
      },
      absl::StrCat("sim://", uri.scenario_name, "?seed=", uri.seed, " (R2000 emulator on 127.0.0.1:",
                   s->emulator_->http_port(), ")"));
  return s;
}

}  // namespace legd
