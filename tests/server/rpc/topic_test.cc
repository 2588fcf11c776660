// The publish hub's fan-out under concurrency, without gRPC: one pipeline
// thread publishing, subscribers coming and going on other threads, each
// draining its latest-wins slot on a thread of its own (as a stream's
// writes complete on gRPC's threads), stats read meanwhile, then close. Run
// under ThreadSanitizer by scripts/test --sanitize=thread, where the gRPC
// tests cannot be (docs/reliability.md).

#include "server/rpc/topic.h"

#include <atomic>
#include <thread>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "legd/v1/perception_service.pb.h"

namespace legd::rpc {
namespace {

// A latest-wins slot drained by its own thread.
class DrainingSubscriber final : public Topic<v1::Scan>::Subscriber {
 public:
  explicit DrainingSubscriber(int variant) : variant_(variant) {
    thread_ = std::thread([this] { Drain(); });
  }
  ~DrainingSubscriber() override {
    {
      legd::MutexLock l(&mu_);
      stop_ = true;
    }
    thread_.join();
  }
  int variant() const override { return variant_; }
  void Offer(const std::shared_ptr<const TopicFrame<v1::Scan>>& frame) override {
    legd::MutexLock l(&mu_);
    if (pending_ != nullptr) ++replaced_;
    pending_ = frame;
  }
  void Close(const absl::Status&) override {
    legd::MutexLock l(&mu_);
    closed_ = true;
  }

  struct Seen {
    uint64_t frames = 0, replaced = 0, out_of_order = 0, wrong_variant = 0, wire_differs = 0;
    bool closed = false;
  };
  Seen seen() const {
    legd::MutexLock l(&mu_);
    return {frames_, replaced_, out_of_order_, wrong_variant_, wire_differs_, closed_};
  }

 private:
  bool Ready() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return stop_ || pending_ != nullptr; }
  void Drain() {
    legd::MutexLock l(&mu_);
    while (true) {
      mu_.Await(absl::Condition(this, &DrainingSubscriber::Ready));
      if (stop_) return;
      const std::shared_ptr<const TopicFrame<v1::Scan>> frame = std::move(pending_);
      pending_ = nullptr;
      // "Writing" it: reading the shared frame, and copying its wire form as
      // a stream does, while the pipeline may be building the next one.
      const v1::Scan* f = &frame->msg;
      if (f->sequence() <= last_sequence_) ++out_of_order_;
      if (f->frame_id() != absl::StrCat("variant-", variant_)) ++wrong_variant_;
      grpc::ByteBuffer wire(frame->wire);
      v1::Scan sent;
      if (!grpc::SerializationTraits<v1::Scan>::Deserialize(&wire, &sent).ok() ||
          sent.SerializeAsString() != f->SerializeAsString()) {
        ++wire_differs_;
      }
      last_sequence_ = f->sequence();
      ++frames_;
    }
  }

  const int variant_;
  mutable legd::Mutex mu_;
  std::shared_ptr<const TopicFrame<v1::Scan>> pending_ ABSL_GUARDED_BY(mu_);
  uint64_t last_sequence_ ABSL_GUARDED_BY(mu_) = 0;
  uint64_t frames_ ABSL_GUARDED_BY(mu_) = 0, replaced_ ABSL_GUARDED_BY(mu_) = 0;
  uint64_t out_of_order_ ABSL_GUARDED_BY(mu_) = 0, wrong_variant_ ABSL_GUARDED_BY(mu_) = 0;
  uint64_t wire_differs_ ABSL_GUARDED_BY(mu_) = 0;
  bool closed_ ABSL_GUARDED_BY(mu_) = false;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

TEST(TopicTest, FansOutConcurrentlyWhileSubscribersComeAndGo) {
  auto metrics = metrics::CreateNullRegistry();
  Topic<v1::Scan> topic("StreamScans", metrics.get());
  std::atomic<bool> done{false};

  // Subscribers that stay for the whole run, one per variant.
  auto stay0 = std::make_shared<DrainingSubscriber>(0);
  auto stay1 = std::make_shared<DrainingSubscriber>(1);
  ASSERT_TRUE(topic.Subscribe(stay0).ok());
  ASSERT_TRUE(topic.Subscribe(stay1).ok());

  std::thread pipeline([&] {
    for (int i = 0; i < 3000; ++i) {
      topic.Publish(
          [&](int variant, v1::Scan* m) {
            m->set_frame_id(absl::StrCat("variant-", variant));
            m->mutable_ranges_m()->Resize(64, static_cast<float>(i));
          },
          absl::FromUnixSeconds(1'700'000'000) + absl::Milliseconds(i));
      if (i % 16 == 0) std::this_thread::yield();
    }
    done = true;
  });
  std::vector<std::thread> churn;
  for (int t = 0; t < 3; ++t) {
    churn.emplace_back([&, t] {
      while (!done) {
        auto s = std::make_shared<DrainingSubscriber>(t);
        if (!topic.Subscribe(s).ok()) return;
        absl::SleepFor(absl::Microseconds(300));
        topic.Unsubscribe(s.get());
      }
    });
  }
  std::thread reader([&] {
    uint64_t last = 0;
    while (!done) {
      const TopicStats st = topic.stats();
      EXPECT_GE(st.published, last);
      last = st.published;
      std::this_thread::yield();
    }
  });
  pipeline.join();
  for (auto& t : churn) t.join();
  reader.join();
  topic.CloseAll(absl::UnavailableError("legd is shutting down"));
  EXPECT_FALSE(topic.Subscribe(std::make_shared<DrainingSubscriber>(0)).ok());

  absl::SleepFor(absl::Milliseconds(50));  // let the slots drain
  for (const auto& s : {stay0, stay1}) {
    const auto seen = s->seen();
    EXPECT_GT(seen.frames, 0u);
    EXPECT_EQ(seen.frames + seen.replaced, 3000u)
        << "every frame delivered or replaced by a newer one";
    EXPECT_EQ(seen.out_of_order, 0u);
    EXPECT_EQ(seen.wrong_variant, 0u);
    EXPECT_EQ(seen.wire_differs, 0u) << "the bytes written are the frame's own";
    EXPECT_TRUE(seen.closed);
  }
  EXPECT_EQ(topic.stats().published, 3000u);
  EXPECT_EQ(topic.stats().subscribers, 2u);
}

}  // namespace
}  // namespace legd::rpc
