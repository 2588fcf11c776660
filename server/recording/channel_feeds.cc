#include "server/recording/channel_feeds.h"

#include <utility>

#include "foxglove/FrameTransform.pb.h"
#include "foxglove/LaserScan.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "google/protobuf/util/time_util.h"
#include "legd/v1/daemon.pb.h"
#include "server/recording/foxglove_frames.h"
#include "server/recording/mcap_recorder.h"
#include "server/recording/protobuf_schema.h"
#include "server/rpc/frame_transform.h"

namespace legd::recording {
namespace {

using google::protobuf::util::TimeUtil;

uint64_t Nanos(const google::protobuf::Timestamp& t) {
  const int64_t ns = TimeUtil::TimestampToNanoseconds(t);
  return ns > 0 ? static_cast<uint64_t>(ns) : 0;
}

template <typename Msg>
ChannelSpec Spec(std::string topic) {
  const auto* d = Msg::descriptor();
  return ChannelSpec{std::move(topic), d->full_name(), FileDescriptorSetOf(d)};
}

// The frame as legd sent it to its gRPC subscribers: the bytes the topic
// serialised once.
std::string WireBytes(const grpc::ByteBuffer& wire) {
  std::vector<grpc::Slice> slices;
  std::string out;
  if (!wire.Dump(&slices).ok()) return out;
  out.reserve(wire.Length());
  for (const grpc::Slice& s : slices)
    out.append(reinterpret_cast<const char*>(s.begin()), s.size());
  return out;
}

// Frames are logged at their publish time (when legd sent them, host wall
// clock) and published at their scan's acquisition time.
template <typename Msg>
void WriteLegd(size_t channel, const rpc::TopicFrame<Msg>& f, MessageSink& out) {
  out.Write(channel, Nanos(f.msg.publish_time()), Nanos(f.msg.acquisition_time()),
            WireBytes(f.wire));
}

template <typename Msg, typename Foxglove>
void WriteFoxglove(size_t channel, const Msg& frame, const Foxglove& m, MessageSink& out) {
  out.Write(channel, Nanos(frame.publish_time()), Nanos(frame.acquisition_time()),
            m.SerializeAsString());
}

}  // namespace

// Open while subscribed. A topic hands a frame to its subscribers outside
// its own lock, so a frame may still be on its way to a feed that was just
// unsubscribed: the gate turns it away, and closing it waits out a hand-over
// in progress, so nothing reaches `enqueue` after Unsubscribe.
struct ChannelFeeds::Gate {
  legd::Mutex mu;
  bool open ABSL_GUARDED_BY(mu) = true;
};

namespace {

// One topic's subscriber: queues a reference to each frame with the
// conversion to run off the scan thread. Never waits but for the gate.
template <typename Msg>
class TopicFeed final : public rpc::Topic<Msg>::Subscriber {
 public:
  using Convert = std::function<void(const rpc::TopicFrame<Msg>& frame, MessageSink& out)>;
  TopicFeed(int variant, std::shared_ptr<ChannelFeeds::Gate> gate, ChannelFeeds::Enqueue enqueue,
            Convert convert)
      : variant_(variant),
        gate_(std::move(gate)),
        enqueue_(std::move(enqueue)),
        convert_(std::make_shared<const Convert>(std::move(convert))) {}

  int variant() const override { return variant_; }
  void Offer(const std::shared_ptr<const rpc::TopicFrame<Msg>>& frame) override {
    // The Foxglove copies take about twice the legd frame (doubles).
    const size_t bytes = 3 * frame->wire.Length() + 256;
    legd::MutexLock l(&gate_->mu);
    if (!gate_->open) return;
    enqueue_(bytes, [frame, convert = convert_](MessageSink& out) { (*convert)(*frame, out); });
  }
  void Close(const absl::Status&) override {}

 private:
  const int variant_;
  const std::shared_ptr<ChannelFeeds::Gate> gate_;
  const ChannelFeeds::Enqueue enqueue_;
  const std::shared_ptr<const Convert> convert_;
};

}  // namespace

std::vector<ChannelSpec> RecordingChannels(bool foxglove) {
  std::vector<ChannelSpec> specs = {
      Spec<v1::Scan>("/legd/scans"),
      Spec<v1::LegClusterFrame>("/legd/leg_clusters"),
      Spec<v1::TrackFrame>("/legd/tracks"),
      Spec<v1::TargetLock>("/legd/target_lock"),
      Spec<v1::VelocitySetpoint>("/legd/setpoints"),
      Spec<v1::ComponentStatus>("/legd/status"),
  };
  if (!foxglove) return specs;
  specs.push_back(Spec<foxglove::LaserScan>("/scan"));
  specs.push_back(Spec<foxglove::FrameTransform>("/tf"));
  specs.push_back(Spec<foxglove::SceneUpdate>("/people"));
  specs.push_back(Spec<foxglove::SceneUpdate>("/leg_clusters"));
  specs.push_back(Spec<foxglove::SceneUpdate>("/target"));
  specs.push_back(Spec<foxglove::SceneUpdate>("/stop_zone"));
  return specs;
}

ChannelFeeds::ChannelFeeds(const v1::DaemonConfig& config, const Clock* clock,
                           rpc::LivePublisher* hub, daemon::ComponentRegistry* components)
    : clock_(clock),
      hub_(hub),
      components_(components),
      base_frame_id_(config.robot().base_frame_id()),
      odom_frame_id_(config.robot().odom_frame_id()),
      stop_radius_m_(std::make_shared<std::atomic<double>>(
          config.following().controller().footprint_radius_m() +
          config.following().controller().stop_margin_m())) {
  sensors_on_base_[config.robot().sensor_frame_id()] =
      rpc::FrameTransform::SensorOnBase(config.robot());
  for (const v1::SensorConfig& s : config.source().sensors()) {
    sensors_on_base_[s.frame_id().empty() ? s.name() : s.frame_id()] =
        Rigid2{s.x_m(), s.y_m(), s.yaw_rad()};
  }
}

ChannelFeeds::~ChannelFeeds() { Unsubscribe(); }

absl::Status ChannelFeeds::Subscribe(bool fox, Enqueue enqueue) {
  legd::MutexLock l(&mu_);
  UnsubscribeLocked();
  auto gate = std::make_shared<Gate>();
  // The listener before the snapshot, so no change falls between them (one
  // may come twice; the later copy is as new as the first).
  listener_ = components_->AddChangeListener(
      [this, enqueue](const daemon::ComponentRegistry::Entry& e) { PostComponent(e, enqueue); });
  for (const daemon::ComponentRegistry::Entry& e : components_->Snapshot())
    PostComponent(e, enqueue);

  auto scans = std::make_shared<TopicFeed<v1::Scan>>(
      0, gate, enqueue, [this, fox](const rpc::TopicFrame<v1::Scan>& f, MessageSink& out) {
        WriteLegd(kScans, f, out);
        if (!fox) return;
        WriteFoxglove(kFoxgloveScan, f.msg, FoxgloveLaserScan(f.msg), out);
        const auto on_base = sensors_on_base_.find(f.msg.frame_id());
        const Rigid2 mount = on_base != sensors_on_base_.end() ? on_base->second : Rigid2{};
        WriteFoxglove(kTransforms, f.msg, SensorOnBase(f.msg, base_frame_id_, mount), out);
        if (f.msg.has_odometry_pose()) {
          WriteFoxglove(kTransforms, f.msg,
                        BaseInOdom(f.msg, odom_frame_id_, base_frame_id_, mount), out);
        }
      });
  auto clusters = std::make_shared<TopicFeed<v1::LegClusterFrame>>(
      rpc::LivePublisher::ClusterVariant(v1::FRAME_SENSOR, false), gate, enqueue,
      [fox](const rpc::TopicFrame<v1::LegClusterFrame>& f, MessageSink& out) {
        WriteLegd(kLegClusters, f, out);
        if (fox) WriteFoxglove(kClusterScene, f.msg, FoxgloveClusters(f.msg), out);
      });
  auto tracks = std::make_shared<TopicFeed<v1::TrackFrame>>(
      rpc::LivePublisher::TrackVariant(v1::FRAME_BASE, false), gate, enqueue,
      [fox](const rpc::TopicFrame<v1::TrackFrame>& f, MessageSink& out) {
        WriteLegd(kTracks, f, out);
        if (fox) WriteFoxglove(kPeople, f.msg, FoxglovePeople(f.msg), out);
      });
  auto lock = std::make_shared<TopicFeed<v1::TargetLock>>(
      rpc::FrameTransform::Index(v1::FRAME_BASE), gate, enqueue,
      [fox](const rpc::TopicFrame<v1::TargetLock>& f, MessageSink& out) {
        WriteLegd(kTargetLock, f, out);
        if (fox) WriteFoxglove(kTargetScene, f.msg, FoxgloveTarget(f.msg), out);
      });
  auto setpoints = std::make_shared<TopicFeed<v1::VelocitySetpoint>>(
      0, gate, enqueue,
      [fox, stop_radius = stop_radius_m_](const rpc::TopicFrame<v1::VelocitySetpoint>& f,
                                          MessageSink& out) {
        WriteLegd(kSetpoints, f, out);
        if (fox) WriteFoxglove(kStopZone, f.msg, FoxgloveStopZone(f.msg, stop_radius->load()), out);
      });

  absl::Status subscribed = hub_->scans().Subscribe(scans);
  subscribed.Update(hub_->clusters().Subscribe(clusters));
  subscribed.Update(hub_->tracks().Subscribe(tracks));
  subscribed.Update(hub_->target_lock().Subscribe(lock));
  subscribed.Update(hub_->setpoints().Subscribe(setpoints));
  gate_ = gate;
  unsubscribe_ = [this, s = scans.get(), c = clusters.get(), t = tracks.get(), k = lock.get(),
                  p = setpoints.get()] {
    hub_->scans().Unsubscribe(s);
    hub_->clusters().Unsubscribe(c);
    hub_->tracks().Unsubscribe(t);
    hub_->target_lock().Unsubscribe(k);
    hub_->setpoints().Unsubscribe(p);
  };
  feeds_ = {scans, clusters, tracks, lock, setpoints};
  if (!subscribed.ok()) {
    UnsubscribeLocked();
    return absl::UnavailableError(subscribed.message());
  }
  return absl::OkStatus();
}

void ChannelFeeds::PostComponent(const daemon::ComponentRegistry::Entry& e,
                                 const Enqueue& enqueue) const {
  v1::ComponentStatus m = e.ToProto();
  // Logged when seen: a component's state may have begun long before.
  const uint64_t at = LogTimeNs(clock_->Now());
  const size_t bytes = m.ByteSizeLong() + 64;
  enqueue(bytes, [m = std::move(m), at](MessageSink& out) {
    out.Write(kStatus, at, at, m.SerializeAsString());
  });
}

void ChannelFeeds::Unsubscribe() {
  legd::MutexLock l(&mu_);
  UnsubscribeLocked();
}

void ChannelFeeds::UnsubscribeLocked() {
  if (listener_ != 0) components_->RemoveChangeListener(listener_);
  listener_ = 0;
  if (unsubscribe_) unsubscribe_();
  unsubscribe_ = nullptr;
  if (gate_ != nullptr) {
    legd::MutexLock g(&gate_->mu);
    gate_->open = false;
  }
  gate_ = nullptr;
  feeds_.clear();
}

void ChannelFeeds::SetFollowing(const v1::FollowingConfig& following) {
  stop_radius_m_->store(following.controller().footprint_radius_m() +
                        following.controller().stop_margin_m());
}

}  // namespace legd::recording
