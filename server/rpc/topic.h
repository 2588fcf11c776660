#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "base/metrics.h"
#include "base/mutex.h"
#include "google/protobuf/util/time_util.h"
#include "grpcpp/impl/codegen/proto_utils.h"
#include "grpcpp/support/byte_buffer.h"

namespace legd::rpc {

// Counters of one stream kind, for GetStatus and tests.
struct TopicStats {
  std::string rpc;
  size_t subscribers = 0;
  uint64_t published = 0;
  uint64_t sent = 0;
  uint64_t dropped = 0;
};

// A published frame: the message and its wire form, serialised once on
// publishing for every subscriber of its variant (each stream writing the
// message itself would serialise it once per subscriber).
template <typename Msg>
struct TopicFrame {
  Msg msg;
  grpc::ByteBuffer wire;
};

// One stream kind (e.g. StreamTracks) of the publish hub: the pipeline
// publishes each frame once; every subscriber gets it through its own
// latest-wins slot (TopicWriter), so publishing never waits on a client.
// A subscriber asks for a `variant` (coordinate frame, filters); each frame
// is built once per variant that has subscribers, and not at all when there
// are none. Thread-safe.
//
// Msg is a streamed frame message: it has `sequence` and `publish_time`
// fields (streams.proto), which Publish fills in.
template <typename Msg>
class Topic {
 public:
  class Subscriber {
   public:
    virtual ~Subscriber() = default;
    virtual int variant() const = 0;
    // Must not block: it hands the frame over or keeps it for later.
    virtual void Offer(const std::shared_ptr<const TopicFrame<Msg>>& frame) = 0;
    // The daemon is stopping: finish the stream with `why`.
    virtual void Close(const absl::Status& why) = 0;
    // Whether frames may be held back (a max_rate_hz), so FlushHeld matters.
    virtual bool rate_limited() const { return false; }
    // Sends a frame held back by the rate once its slot has come, so the
    // last frame - the zero that stopped the robot - arrives even when no
    // newer one follows. Must not block.
    virtual void FlushHeld() {}
  };

  Topic(std::string rpc, metrics::Registry* m)
      : rpc_(std::move(rpc)),
        subscribers_gauge_(
            m->NewGaugeFamily("legd_stream_subscribers", "Open streaming RPCs by RPC")
                ->Add({{"rpc", rpc_}})),
        sent_(m->NewCounterFamily("legd_stream_frames_sent_total",
                                  "Frames written to subscribers by RPC")
                  ->Add({{"rpc", rpc_}})),
        dropped_(m->NewCounterFamily(
                      "legd_stream_frames_dropped_total",
                      "Frames a subscriber missed because it was still receiving the previous "
                      "one (latest-wins), by RPC")
                     ->Add({{"rpc", rpc_}})) {}

  const std::string& rpc() const { return rpc_; }

  // FAILED_PRECONDITION once the topic is closed (the daemon is stopping).
  absl::Status Subscribe(std::shared_ptr<Subscriber> s) {
    legd::MutexLock l(&mu_);
    if (closed_) return absl::FailedPreconditionError("legd is shutting down");
    if (s->rate_limited()) rate_limited_.fetch_add(1, std::memory_order_relaxed);
    subscribers_.push_back(std::move(s));
    subscribers_gauge_->Set(static_cast<double>(subscribers_.size()));
    return absl::OkStatus();
  }

  void Unsubscribe(const Subscriber* s) {
    legd::MutexLock l(&mu_);
    for (auto it = subscribers_.begin(); it != subscribers_.end(); ++it) {
      if (it->get() == s) {
        if (s->rate_limited()) rate_limited_.fetch_sub(1, std::memory_order_relaxed);
        subscribers_.erase(it);
        break;
      }
    }
    subscribers_gauge_->Set(static_cast<double>(subscribers_.size()));
  }

  size_t num_subscribers() const {
    legd::MutexLock l(&mu_);
    return subscribers_.size();
  }

  // Publishes one frame: `build(variant, &msg)` fills it for each variant
  // some subscriber wants. The sequence advances whether or not anyone
  // listens, so every subscriber sees its own gaps.
  void Publish(const std::function<void(int variant, Msg* msg)>& build, absl::Time now) {
    std::vector<std::shared_ptr<Subscriber>> snapshot;
    uint64_t sequence;
    {
      legd::MutexLock l(&mu_);
      sequence = ++published_;
      if (closed_) return;
      snapshot = subscribers_;
    }
    // Offers run outside the topic's lock: a write may complete inline and
    // end its stream, which unsubscribes. The snapshot keeps each
    // subscriber alive until its offer returns.
    std::vector<std::pair<int, std::shared_ptr<const TopicFrame<Msg>>>> built;
    for (const auto& s : snapshot) {
      const int v = s->variant();
      const auto made =
          std::find_if(built.begin(), built.end(), [v](const auto& b) { return b.first == v; });
      std::shared_ptr<const TopicFrame<Msg>> frame;
      if (made != built.end()) {
        frame = made->second;
      } else {
        auto f = std::make_shared<TopicFrame<Msg>>();
        build(v, &f->msg);
        f->msg.set_sequence(sequence);
        *f->msg.mutable_publish_time() =
            google::protobuf::util::TimeUtil::NanosecondsToTimestamp(absl::ToUnixNanos(now));
        bool own_buffer;
        // A frame that cannot be encoded (none today: every field is set
        // by the pipeline) reaches no subscriber of its variant, and is
        // counted as dropped once.
        if (grpc::SerializationTraits<Msg>::Serialize(f->msg, &f->wire, &own_buffer).ok()) {
          frame = f;
        } else {
          CountDropped();
        }
        built.emplace_back(v, frame);
      }
      if (frame != nullptr) s->Offer(frame);
    }
  }

  // Lets every rate-limited subscriber send the frame it holds, if its slot
  // has come (LivePublisher calls it every millisecond). Nothing to do, and
  // no lock taken, while no subscriber has a max_rate_hz.
  void FlushHeld() {
    if (rate_limited_.load(std::memory_order_relaxed) == 0) return;
    std::vector<std::shared_ptr<Subscriber>> snapshot;
    {
      legd::MutexLock l(&mu_);
      snapshot = subscribers_;
    }
    for (const auto& s : snapshot) {
      if (s->rate_limited()) s->FlushHeld();
    }
  }

  // Finishes every stream with `why` and refuses new ones.
  void CloseAll(const absl::Status& why) {
    std::vector<std::shared_ptr<Subscriber>> snapshot;
    {
      legd::MutexLock l(&mu_);
      closed_ = true;
      snapshot = subscribers_;
    }
    for (const auto& s : snapshot) s->Close(why);
  }

  void CountSent() {
    sent_total_.fetch_add(1, std::memory_order_relaxed);
    sent_->Increment();
  }
  void CountDropped() {
    dropped_total_.fetch_add(1, std::memory_order_relaxed);
    dropped_->Increment();
  }

  TopicStats stats() const {
    TopicStats t;
    t.rpc = rpc_;
    {
      legd::MutexLock l(&mu_);
      t.subscribers = subscribers_.size();
      t.published = published_;
    }
    t.sent = sent_total_.load(std::memory_order_relaxed);
    t.dropped = dropped_total_.load(std::memory_order_relaxed);
    return t;
  }

 private:
  const std::string rpc_;
  mutable legd::Mutex mu_;
  std::vector<std::shared_ptr<Subscriber>> subscribers_ ABSL_GUARDED_BY(mu_);
  uint64_t published_ ABSL_GUARDED_BY(mu_) = 0;
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  std::atomic<int> rate_limited_{0};
  std::atomic<uint64_t> sent_total_{0};
  std::atomic<uint64_t> dropped_total_{0};
  metrics::Gauge* subscribers_gauge_;
  metrics::Counter* sent_;
  metrics::Counter* dropped_;
};

}  // namespace legd::rpc
