#include "server/rpc/publish_scans_reactor.h"

#include "absl/strings/str_cat.h"
#include "drivers/source/scan_message.h"
#include "proto/grpc_status.h"

namespace legd::rpc {

PublishScansReactor::PublishScansReactor(std::unique_ptr<source::ScanIngestInterface::Feed> feed,
                                         std::unique_ptr<StreamLimiter::Ticket> ticket,
                                         std::string sensor_frame_id, const Clock* clock,
                                         const SteadyWallTime* wall,
                                         v1::PublishScansResponse* response)
    : feed_(std::move(feed)),
      ticket_(std::move(ticket)),
      sensor_frame_id_(std::move(sensor_frame_id)),
      clock_(clock),
      wall_(wall),
      response_(response) {
  StartRead(&request_);
}

void PublishScansReactor::OnReadDone(bool ok) {
  if (!ok) {  // the client closed its side (or the call was cancelled)
    response_->set_scans_accepted(accepted_);
    feed_.reset();
    Finish(grpc::Status::OK);
    return;
  }
  // Stamped first: decoding and checking must not make the scan look younger.
  const MonoTime arrival = clock_->Monotonic();
  // An undated scan is dated on the monotonic clock shown as wall time, so
  // a wall-clock step cannot make consecutive scans run back.
  const absl::Time arrival_wall = wall_->At(arrival);
  const auto refuse = [this](const absl::Status& why) {
    feed_.reset();
    Finish(ToGrpcStatus(
        absl::Status(why.code(), absl::StrCat("scan #", accepted_, " of this call (the ", accepted_,
                                              " before it were processed): ", why.message()))));
  };
  auto frame = source::ScanFrameFromMessage(request_, sensor_frame_id_, arrival_wall, arrival);
  if (!frame.ok()) return refuse(frame.status());
  // A dated scan that waited in gRPC's buffers is as old as it waited.
  if (request_.scan().has_acquisition_time()) {
    frame->arrival = frame->arrival - lag_.Excess(frame->scan.acquisition_time, arrival_wall);
  }
  if (absl::Status s = feed_->Publish(*frame); !s.ok()) return refuse(s);
  ++accepted_;
  StartRead(&request_);
}

}  // namespace legd::rpc
