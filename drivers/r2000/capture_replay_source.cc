#include "drivers/r2000/capture_replay_source.h"

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "base/status_macros.h"
#include "drivers/r2000/capture_file.h"
#include "drivers/r2000/scan_assembler.h"
#include "proto/uri_fields.h"

namespace legd::r2000 {

absl::StatusOr<v1::CaptureSourceConfig> CaptureReplaySource::ConfigFromUri(const SourceUri& uri) {
  if (uri.path.empty())
    return absl::InvalidArgumentError("capture:// needs a file: capture://FILE");
  v1::CaptureSourceConfig c;
  c.set_path(uri.path);
  RETURN_IF_ERROR(SetFieldsFromUriParams("capture", uri.params, {"path"}, &c));
  return c;
}

absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> CaptureReplaySource::Create(
    const v1::CaptureSourceConfig& config, source::SourceContext context) {
  Options o;
  o.path = config.path();
  o.loop = config.loop();
  o.rate = config.rate();
  ASSIGN_OR_RETURN(auto packets, ReadCaptureFile(o.path));
  return std::make_unique<CaptureReplaySource>(
      std::move(o), std::move(packets), std::move(context.on_frame), std::move(context.on_state));
}

void CaptureReplaySource::Run() {
  on_state_(v1::COMPONENT_STATE_RUNNING,
            absl::StrCat("capture://", options_.path, " (", packets_.size(), " packets at ",
                         options_.rate, "x", options_.loop ? ", looping" : "", ")"));
  const double t0 = packets_.front().header.timestamp_s();
  // One loop lasts the capture's span plus one packet interval.
  const double span = packets_.back().header.timestamp_s() - t0 +
                      (packets_.size() > 1 ? (packets_.back().header.timestamp_s() - t0) /
                                                 static_cast<double>(packets_.size() - 1)
                                           : 0.01);
  // Paced on the monotonic clock, stamped with it shown as wall time.
  const RealClock clock;
  const SteadyWallTime wall(clock);
  const MonoTime start = clock.Monotonic();
  // A recording has no session to negotiate: the settings it was scanned
  // with are those of its first packet, and packets that differ from them
  // are dropped as a live sensor's would be.
  const PacketHeader& h0 = packets_.front().header;
  ScanAssembler assembler({static_cast<int>(h0.scan_frequency_mhz / 1000), h0.num_points_scan});
  size_t scans = 0;
  // Each loop continues the scan numbering, as a sensor that kept running
  // would; jumping back would look like late packets.
  const uint16_t numbers = static_cast<uint16_t>(packets_.back().header.scan_number -
                                                 packets_.front().header.scan_number + 1);
  for (int loop = 0;; ++loop) {
    for (ScanPacket p : packets_) {
      p.header.scan_number = static_cast<uint16_t>(p.header.scan_number + loop * numbers);
      const double when = loop * span + (p.header.timestamp_s() - t0);
      const MonoTime due = start + absl::Seconds(when / options_.rate);
      if (!SleepUntil(due)) return;
      if (auto scan = assembler.Add(p)) {
        ScanFrame f;
        f.scan = std::move(*scan);
        f.scan.acquisition_time = wall.At(due);
        f.bag_time = f.scan.acquisition_time;
        on_frame_(f, scans++);
      }
    }
    if (!options_.loop) break;
  }
  on_state_(v1::COMPONENT_STATE_STOPPED,
            absl::StrCat("capture://", options_.path, ": end after ", scans, " scans"));
}

}  // namespace legd::r2000
