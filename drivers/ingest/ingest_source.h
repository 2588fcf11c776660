#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/time/time.h"
#include "base/mutex.h"
#include "drivers/source/source_registry.h"

namespace legd::ingest {

// Scans from another process (ingest://[NAME]): a client feeds them with
// Perception.PublishScans, one client at a time, and each runs through the
// daemon's per-scan work on the feeding call's thread, so the client feels
// the pipeline's pace (gRPC flow control) rather than legd queueing. The
// scan period is measured from arrivals; arrivals are stamped by the RPC
// layer when it read the scan.
class IngestSource final : public source::ScanSourceInterface, public source::ScanIngestInterface {
 public:
  // `name` names the source in status ("ingest" by default).
  IngestSource(std::string name, source::SourceContext context);
  ~IngestSource() override { Stop(); }

  void Start() override;
  // Waits for a scan being processed; refuses every later one and every
  // new feed.
  void Stop() override;
  source::ScanIngestInterface* Ingest() override { return this; }

  absl::StatusOr<std::unique_ptr<Feed>> Open(const std::string& feeder) override;

 private:
  class OpenFeed;
  absl::Status Publish(const ScanFrame& frame);
  void Close(uint64_t scans);

  const std::string uri_;
  const FrameCallback on_frame_;
  const StateCallback on_state_;
  legd::Mutex mu_;
  bool stopped_ ABSL_GUARDED_BY(mu_) = false;
  std::string feeder_ ABSL_GUARDED_BY(mu_);  // empty: no feed open
  size_t frames_ ABSL_GUARDED_BY(mu_) = 0;
  absl::Time last_acquisition_ ABSL_GUARDED_BY(mu_) = absl::InfinitePast();
};

// ingest://[NAME] (no keys).
absl::Status RegisterIngestSource(source::SourceRegistry* registry);

}  // namespace legd::ingest
