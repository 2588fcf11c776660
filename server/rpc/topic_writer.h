#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <utility>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"
#include "grpcpp/support/server_callback.h"
#include "proto/grpc_status.h"
#include "server/rpc/stream_limiter.h"
#include "server/rpc/topic.h"

namespace legd::rpc {

// The server side of one streaming RPC on the callback API: at most one
// write in flight, and a latest-wins slot for the frame that arrives while
// one is - a newer frame replaces it, counted as a drop - so a slow or
// stalled client costs the pipeline nothing and only ever gets stale by one
// frame. max_rate_hz holds frames back (the newest is kept) until the
// interval has passed; a held frame goes out with the next frame or, when
// none comes, from FlushHeld at its slot. The rate runs on the clock's
// monotonic reading: a wall-clock step neither stalls nor floods a stream. StartWrite and Finish
// are called outside the lock (a reaction may run inline); Finish only when no write is in flight.
//
// It writes each frame's wire form, serialised once by the topic (the
// handlers are the services' raw methods, so gRPC sends the bytes as they
// are); copying a grpc::ByteBuffer takes references to its slices.
//
// Lifetime: owned by shared_ptrs (the topic's list and a self reference
// dropped in OnDone), so a publisher that still holds it after the stream
// ended never touches freed memory.
template <typename Msg>
class TopicWriter final : public grpc::ServerWriteReactor<grpc::ByteBuffer>,
                          public Topic<Msg>::Subscriber,
                          public std::enable_shared_from_this<TopicWriter<Msg>> {
 public:
  // Subscribes a new writer and returns the reactor for the handler. If the
  // topic is closed the stream finishes with UNAVAILABLE at once.
  // `variant_hold` keeps a leased variant (TrackFilterSet) until the writer
  // is gone.
  static grpc::ServerWriteReactor<grpc::ByteBuffer>* Start(
      Topic<Msg>* topic, int variant, double max_rate_hz,
      std::unique_ptr<StreamLimiter::Ticket> ticket, const Clock* clock,
      std::shared_ptr<const void> variant_hold = nullptr) {
    std::shared_ptr<TopicWriter> w(
        new TopicWriter(topic, variant, max_rate_hz, std::move(ticket), clock));
    w->variant_hold_ = std::move(variant_hold);
    w->self_ = w;
    if (absl::Status s = topic->Subscribe(w); !s.ok()) {
      w->FinishOrDefer(ToGrpcStatus(absl::UnavailableError(s.message())));
    }
    return w.get();
  }

  int variant() const override { return variant_; }

  void Offer(const std::shared_ptr<const TopicFrame<Msg>>& frame) override {
    const grpc::ByteBuffer* to_write = nullptr;
    {
      legd::MutexLock l(&mu_);
      if (finishing_ || close_pending_) return;
      if (in_flight_) {
        if (pending_ != nullptr) topic_->CountDropped();
        pending_ = frame;
        return;
      }
      const MonoTime now = clock_->Monotonic();
      if (!RateAllowsLocked(now)) {
        pending_ = frame;  // held back by the client's own max_rate_hz: not a drop
        return;
      }
      to_write = BeginWriteLocked(frame, now);
    }
    this->StartWrite(to_write);
  }

  bool rate_limited() const override { return min_interval_ > absl::ZeroDuration(); }

  void FlushHeld() override {
    const grpc::ByteBuffer* to_write = nullptr;
    {
      legd::MutexLock l(&mu_);
      if (finishing_ || close_pending_ || in_flight_ || pending_ == nullptr) return;
      const MonoTime now = clock_->Monotonic();
      if (!RateAllowsLocked(now)) return;
      to_write = BeginWriteLocked(std::move(pending_), now);
    }
    this->StartWrite(to_write);
  }

  void Close(const absl::Status& why) override { FinishOrDefer(ToGrpcStatus(why)); }

  void OnWriteDone(bool ok) override {
    const grpc::ByteBuffer* to_write = nullptr;
    bool finish = false;
    grpc::Status status;
    {
      legd::MutexLock l(&mu_);
      in_flight_ = false;
      current_.reset();
      current_wire_.Clear();
      if (ok) topic_->CountSent();
      if (!ok && !close_pending_) {
        // The client is gone; OnCancel usually says so too.
        close_pending_ = true;
        close_status_ = grpc::Status(grpc::StatusCode::CANCELLED, "stream broken");
      }
      if (close_pending_) {
        if (!finishing_) {
          finishing_ = finish = true;
          status = close_status_;
        }
      } else if (pending_ != nullptr) {
        const MonoTime now = clock_->Monotonic();
        if (RateAllowsLocked(now)) to_write = BeginWriteLocked(std::move(pending_), now);
      }
    }
    if (to_write != nullptr) this->StartWrite(to_write);
    if (finish) this->Finish(status);
  }

  void OnCancel() override {
    FinishOrDefer(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
  }

  void OnDone() override {
    topic_->Unsubscribe(this);
    ticket_.reset();
    self_.reset();  // may delete this; nothing after it
  }

 private:
  TopicWriter(Topic<Msg>* topic, int variant, double max_rate_hz,
              std::unique_ptr<StreamLimiter::Ticket> ticket, const Clock* clock)
      : topic_(topic),
        variant_(variant),
        min_interval_(max_rate_hz > 0 ? absl::Seconds(1.0 / max_rate_hz) : absl::ZeroDuration()),
        ticket_(std::move(ticket)),
        clock_(clock) {}

  const grpc::ByteBuffer* BeginWriteLocked(std::shared_ptr<const TopicFrame<Msg>> frame,
                                           MonoTime now) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    current_ = std::move(frame);
    current_wire_ = current_->wire;
    pending_.reset();
    in_flight_ = true;
    // The next slot on a grid of min_interval: a frame up to a quarter
    // interval early is taken (scans jitter around the period, and holding
    // one back would halve a rate equal to the scan rate), yet the grid
    // moves a whole interval per frame, so the long-run rate never exceeds
    // max_rate_hz.
    next_allowed_ = !next_allowed_
                        ? now + min_interval_
                        : std::max(*next_allowed_ + min_interval_, now + min_interval_ * 0.75);
    return &current_wire_;
  }

  bool RateAllowsLocked(MonoTime now) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return !next_allowed_ || now >= *next_allowed_ - min_interval_ / 4;
  }

  void FinishOrDefer(const grpc::Status& status) {
    {
      legd::MutexLock l(&mu_);
      if (finishing_ || close_pending_) return;
      close_pending_ = true;
      close_status_ = status;
      // A write in flight finishes the stream from OnWriteDone.
      if (in_flight_) return;
      finishing_ = true;
    }
    this->Finish(status);
  }

  Topic<Msg>* const topic_;
  const int variant_;
  const absl::Duration min_interval_;
  std::unique_ptr<StreamLimiter::Ticket> ticket_;
  const Clock* clock_;
  std::shared_ptr<TopicWriter> self_;
  std::shared_ptr<const void> variant_hold_;

  legd::Mutex mu_;
  std::shared_ptr<const TopicFrame<Msg>> current_ ABSL_GUARDED_BY(mu_);  // being written
  grpc::ByteBuffer current_wire_ ABSL_GUARDED_BY(mu_);  // this stream's reference to its bytes
  std::shared_ptr<const TopicFrame<Msg>> pending_ ABSL_GUARDED_BY(mu_);  // the latest-wins slot
  bool in_flight_ ABSL_GUARDED_BY(mu_) = false;
  bool close_pending_ ABSL_GUARDED_BY(mu_) = false;
  bool finishing_ ABSL_GUARDED_BY(mu_) = false;
  grpc::Status close_status_ ABSL_GUARDED_BY(mu_);
  std::optional<MonoTime> next_allowed_ ABSL_GUARDED_BY(mu_);  // none before the first write
};

}  // namespace legd::rpc
