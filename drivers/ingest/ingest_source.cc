#include "drivers/ingest/ingest_source.h"

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "proto/uri_fields.h"

namespace legd::ingest {

class IngestSource::OpenFeed final : public source::ScanIngestInterface::Feed {
 public:
  explicit OpenFeed(IngestSource* source) : source_(source) {}
  ~OpenFeed() override { source_->Close(scans_); }
  absl::Status Publish(const ScanFrame& frame) override {
    absl::Status s = source_->Publish(frame);
    if (s.ok()) ++scans_;
    return s;
  }

 private:
  IngestSource* const source_;
  uint64_t scans_ = 0;
};

IngestSource::IngestSource(std::string name, source::SourceContext context)
    : uri_(absl::StrCat("ingest://", name)),
      on_frame_(std::move(context.on_frame)),
      on_state_(std::move(context.on_state)) {}

void IngestSource::Start() {
  on_state_(v1::COMPONENT_STATE_STARTING,
            absl::StrCat(uri_, ": waiting for a client on Perception.PublishScans"));
}

void IngestSource::Stop() {
  legd::MutexLock l(&mu_);  // waits for a scan in the pipeline
  if (stopped_) return;
  stopped_ = true;
  on_state_(v1::COMPONENT_STATE_STOPPED, absl::StrCat(uri_, ": stopped"));
}

absl::StatusOr<std::unique_ptr<source::ScanIngestInterface::Feed>> IngestSource::Open(
    const std::string& feeder) {
  legd::MutexLock l(&mu_);
  if (stopped_) return absl::UnavailableError("legd is shutting down");
  if (!feeder_.empty()) {
    return absl::FailedPreconditionError(
        absl::StrCat(uri_, " is fed by ", feeder_, " already; one client at a time"));
  }
  feeder_ = feeder.empty() ? "a client" : feeder;
  on_state_(v1::COMPONENT_STATE_RUNNING, absl::StrCat(uri_, ": fed by ", feeder_));
  return std::unique_ptr<Feed>(new OpenFeed(this));
}

absl::Status IngestSource::Publish(const ScanFrame& frame) {
  // Held through the pipeline: Stop waits for this scan, and frames never
  // overlap when one feed follows another.
  legd::MutexLock l(&mu_);
  if (stopped_) return absl::UnavailableError("legd is shutting down");
  // The tracker predicts over the time between scans: it must not run
  // back, also when another feed follows this one.
  if (frame.scan.acquisition_time <= last_acquisition_) {
    return absl::InvalidArgumentError(
        absl::StrCat("scan.acquisition_time: ", absl::FormatTime(frame.scan.acquisition_time),
                     " is not after the last scan's ", absl::FormatTime(last_acquisition_)));
  }
  last_acquisition_ = frame.scan.acquisition_time;
  on_frame_(frame, frames_++);
  return absl::OkStatus();
}

void IngestSource::Close(uint64_t scans) {
  legd::MutexLock l(&mu_);
  if (!stopped_) {
    on_state_(v1::COMPONENT_STATE_DEGRADED,
              absl::StrCat(uri_, ": ", feeder_, " stopped feeding after ", scans,
                           " scans; waiting for a client on Perception.PublishScans"));
  }
  feeder_.clear();
}

absl::Status RegisterIngestSource(source::SourceRegistry* registry) {
  return registry->Register(source::TypedSourceKind<v1::IngestSourceConfig>(
      "ingest", "ingest://[NAME]", v1::SourceConfig::kIngest, &v1::SourceConfig::mutable_ingest,
      &v1::SourceConfig::ingest,
      [](const SourceUri& uri) -> absl::StatusOr<v1::IngestSourceConfig> {
        v1::IngestSourceConfig c;
        if (!uri.path.empty()) c.set_name(uri.path);
        RETURN_IF_ERROR(SetFieldsFromUriParams("ingest", uri.params, {"name"}, &c));
        return c;
      },
      [](const v1::IngestSourceConfig& c, source::SourceContext context)
          -> absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> {
        return std::make_unique<IngestSource>(c.name(), std::move(context));
      }));
}

}  // namespace legd::ingest
