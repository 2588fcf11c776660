#include "server/rpc/publish_scans_reactor.h"

#include "absl/strings/str_cat.h"
#include "server/rpc/grpc_status.h"
#include "server/rpc/ingest_scan.h"

namespace legd::rpc {

PublishScansReactor::PublishScansReactor(std::unique_ptr<ScanIngestInterface::Feed> feed,
                                         std::unique_ptr<StreamLimiter::Ticket> ticket, std::string sensor_frame_id,
                                         const Clock* clock, v1::PublishScansResponse* response)
    : feed_(std::move(feed)),
      ticket_(std::move(ticket)),
      sensor_frame_id_(std::move(sensor_frame_id)),
      clock_(clock),
      wall_(*clock),
      response_(response) {
  StartRead(&request_);
}

void PublishScansReactor::OnReadDone(bool ok) {
  if (!ok) {  // the client closed its side (or the call was cancelled)
    response_->set_scans_accepted(accepted_);
    Finish(grpc::Status::OK);
    return;
  }
  // Stamped first: decoding and checking must not make the scan look younger.
  const MonoTime arrival = clock_->Monotonic();
  // An undated scan is dated on the monotonic clock shown as wall time, so
  // a wall-clock step cannot make consecutive scans run back.
  const absl::Time arrival_wall = wall_.At(arrival);
  const auto refuse = [this](const absl::Status& why) {
    Finish(ToGrpcStatus(absl::Status(
        why.code(), absl::StrCat("scan ", accepted_, " of this call (", accepted_, " before it processed): ",
                                 why.message()))));
  };
  auto frame = IngestScanFrame(request_, sensor_frame_id_, arrival_wall, arrival);
  if (!frame.ok()) return refuse(frame.status());
  // The tracker predicts over the time between scans: it must not run back.
  if (frame->scan.acquisition_time <= last_acquisition_) {
    return refuse(absl::InvalidArgumentError(absl::StrCat(
        "scan.acquisition_time: ", absl::FormatTime(frame->scan.acquisition_time), " is not after the previous scan's ",
        absl::FormatTime(last_acquisition_))));
  }
  if (absl::Status s = feed_->Publish(*frame); !s.ok()) return refuse(s);
  last_acquisition_ = frame->scan.acquisition_time;
  ++accepted_;
  StartRead(&request_);
}

}  // namespace legd::rpc
