#pragma once

#include <memory>
#include <string>

#include "absl/time/time.h"
#include "base/clock.h"
#include "drivers/source/scan_source.h"
#include "grpcpp/support/server_callback.h"
#include "legd/v1/perception_service.pb.h"
#include "server/rpc/feed_lag.h"
#include "server/rpc/stream_limiter.h"

namespace legd::rpc {

// One Perception.PublishScans call: reads the client's scans one at a time,
// stamps each with its arrival, checks it and runs it through the feed
// before reading the next, so a client that sends faster than the pipeline
// runs is held back by flow control instead of queueing in legd. The first
// bad scan ends the call with INVALID_ARGUMENT naming it; the client ending
// its stream ends the call with OK and the count.
class PublishScansReactor final : public grpc::ServerReadReactor<v1::PublishScansRequest> {
 public:
  // `wall` dates undated scans: one for the service's life, so scans of
  // consecutive calls never run back across a wall-clock step.
  PublishScansReactor(std::unique_ptr<source::ScanIngestInterface::Feed> feed,
                      std::unique_ptr<StreamLimiter::Ticket> ticket, std::string sensor_frame_id,
                      const Clock* clock, const SteadyWallTime* wall,
                      v1::PublishScansResponse* response);

  void OnReadDone(bool ok) override;
  void OnDone() override { delete this; }

 private:
  // Closed before the call finishes, so a client that hears the end may
  // feed again at once.
  std::unique_ptr<source::ScanIngestInterface::Feed> feed_;
  const std::unique_ptr<StreamLimiter::Ticket> ticket_;  // held for the call's life
  const std::string sensor_frame_id_;
  const Clock* const clock_;
  const SteadyWallTime* const wall_;
  v1::PublishScansResponse* const response_;
  v1::PublishScansRequest request_;
  uint64_t accepted_ = 0;
  FeedLag lag_;
};

}  // namespace legd::rpc
