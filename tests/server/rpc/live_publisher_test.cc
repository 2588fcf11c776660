// The publish hub end to end in one process: the real Perception and
// Following services on a real gRPC server over loopback, fed by the test.

#include "server/rpc/live_publisher.h"

#include <atomic>
#include <thread>

#include "base/metrics.h"
#include "client/legd_client.h"
#include "gmock/gmock.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/support/sync_stream.h"
#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "proto/status_details.h"
#include "server/rpc/following_service.h"
#include "server/rpc/grpc_server.h"
#include "server/rpc/perception_service.h"
#include "server/testing/fake_clock.h"

namespace legd::rpc {
namespace {

using ::testing::HasSubstr;

class FakeControl final : public FollowingControlInterface {
 public:
  absl::Status LockTrack(uint64_t id) override {
    ++calls;
    if (id != 7) return absl::NotFoundError("no confirmed person with track id");
    snapshot.lock.state = following::LockState::kLocked;
    snapshot.lock.track_id = id;
    return absl::OkStatus();
  }
  absl::Status LockNearest() override { return LockTrack(7); }
  void Release() override {
    ++calls;
    snapshot.lock = {};
  }
  void SetEnabled(bool on) override {
    ++calls;
    snapshot.following_enabled = on;
  }
  absl::Status SetEmergencyStop(bool on, const std::string&) override {
    ++calls;
    snapshot.emergency_stop = on;
    return absl::OkStatus();
  }
  following::LockSnapshot Snapshot() const override { return snapshot; }

  following::LockSnapshot snapshot;
  std::atomic<int> calls{0};
};

v1::DaemonConfig Defaults() {
  v1::DaemonConfig c;
  c.mutable_server()->set_grpc_address("127.0.0.1:0");
  MaterializeDefaults(&c);
  return c;
}

LaserScan Scan(int beams) {
  LaserScan s;
  s.acquisition_time = absl::Now();
  s.angle_min_rad = -M_PI;
  s.angle_increment_rad = 2 * M_PI / beams;
  s.range_max_m = 30;
  s.ranges_m.assign(beams, 3.0f);
  return s;
}

class PublishHubTest : public ::testing::Test {
 protected:
  void StartServer(const AuthPolicy& auth, size_t max_streams = 64,
                   const std::string& address = "127.0.0.1:0") {
    auth_ = auth;
    limiter_ = std::make_unique<StreamLimiter>(max_streams);
    v1::DaemonConfig c = Defaults();
    c.mutable_server()->set_grpc_address(address);
    hub_ = std::make_unique<LivePublisher>(c.robot(), c.following().lock(), clock_, metrics_.get());
    const CallEnv env{&auth_, limiter_.get(), clock_};
    perception_ = std::make_unique<PerceptionService>(hub_.get(), env);
    following_ = std::make_unique<FollowingService>(hub_.get(), &control_, env);
    auto s = GrpcServer::Start(c.server(), {{"legd.v1.Perception", perception_.get()},
                                            {"legd.v1.Following", following_.get()}});
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = std::move(*s);
  }
  void SetUp() override { StartServer(AuthPolicy()); }
  void TearDown() override {
    if (hub_) hub_->CloseAll(absl::UnavailableError("test over"));
    if (server_) server_->Shutdown(absl::Seconds(2));
  }

  // One person at (2, 1) of the sensor's frame; `pose`: the sensor in the
  // fixed frame.
  void PublishScan(uint64_t seq, int beams = 900, std::optional<Rigid2> pose = std::nullopt) {
    pipeline::PipelineOutput out;
    tracking::TrackedPerson p;
    p.id = 7;
    p.state = tracking::PersonState::kConfirmed;
    p.sensor_x = p.x = 2;
    p.sensor_y = p.y = 1;
    out.people.push_back(p);
    hub_->OnScan(Scan(beams), seq, seq, pose, out, absl::Now());
  }

  // Waits until `n` subscribers are registered on `t` (the scans topic
  // when not given).
  void AwaitSubscribers(size_t n) { AwaitSubscribers(n, hub_->scans()); }
  template <typename Msg>
  void AwaitSubscribers(size_t n, const Topic<Msg>& t) {
    const absl::Time until = absl::Now() + absl::Seconds(10);
    while (t.num_subscribers() < n && absl::Now() < until) absl::SleepFor(absl::Milliseconds(5));
    ASSERT_EQ(t.num_subscribers(), n);
  }

  RealClock real_clock_;
  legd::testing::FakeClock fake_clock_;
  // What the hub and its writers read: real time, or the fake clock for a
  // test that measures rate limits in the frames' own time.
  const Clock* clock_ = &real_clock_;
  std::unique_ptr<metrics::Registry> metrics_ = metrics::CreateNullRegistry();
  AuthPolicy auth_;
  std::unique_ptr<StreamLimiter> limiter_;
  FakeControl control_;
  std::unique_ptr<LivePublisher> hub_;
  std::unique_ptr<PerceptionService> perception_;
  std::unique_ptr<FollowingService> following_;
  std::unique_ptr<GrpcServer> server_;
};

TEST_F(PublishHubTest, AStalledSubscriberNeverHoldsBackTheOthers) {
  // The stalled client opens a stream and never reads: its frames pile up
  // in the transport until flow control stops the writes, then it drops.
  auto stalled_channel =
      grpc::CreateChannel(server_->listen_address(), grpc::InsecureChannelCredentials());
  auto stalled_stub = v1::Perception::NewStub(stalled_channel);
  grpc::ClientContext stalled_ctx;
  auto stalled = stalled_stub->StreamScans(&stalled_ctx, v1::StreamScansRequest());

  client::LegdClient fast(server_->listen_address(), absl::Seconds(5));
  std::atomic<int> received{0};
  std::atomic<uint64_t> last_seq{0};
  std::atomic<bool> in_order{true};
  std::thread reader([&] {
    // 25200 beams: the densest R2000 scan, ~100 kB per frame.
    (void)fast.WatchScans(
        v1::StreamScansRequest(),
        [&](const v1::Scan& s) {
          if (s.sequence() <= last_seq.load()) in_order = false;
          last_seq = s.sequence();
          return ++received < 1000000;
        },
        absl::Seconds(30));
  });
  AwaitSubscribers(2);
  constexpr int kFrames = 400;
  for (int i = 1; i <= kFrames; ++i) {
    PublishScan(i, 25200);
    absl::SleepFor(absl::Milliseconds(5));
  }
  // The fast client catches up with the last frame.
  const absl::Time until = absl::Now() + absl::Seconds(10);
  while (last_seq.load() < kFrames && absl::Now() < until) absl::SleepFor(absl::Milliseconds(5));
  EXPECT_EQ(last_seq.load(), static_cast<uint64_t>(kFrames));
  EXPECT_TRUE(in_order);
  const TopicStats st = hub_->scans().stats();
  EXPECT_EQ(st.published, static_cast<uint64_t>(kFrames));
  EXPECT_GT(st.dropped, 0u) << "the stalled subscriber must have dropped frames";
  // Nearly every frame reached the fast client: the stalled one cost it nothing.
  EXPECT_GT(received.load(), kFrames * 8 / 10) << "dropped " << st.dropped;
  stalled_ctx.TryCancel();
  hub_->CloseAll(absl::UnavailableError("test over"));
  reader.join();
}

// On the fake clock, moved 10 ms just before each frame is published: the
// writer's clock then reads exactly the newest frame's time whenever it
// decides, so its spacing shows in the sequences whatever the load (on
// real time, a loaded machine stretched the 10 ms sleeps and two frames
// 50 ms apart were 2 sequences apart: the test failed, not the writer).
class PublishHubOnFrameTimeTest : public PublishHubTest {
 protected:
  PublishHubOnFrameTimeTest() { clock_ = &fake_clock_; }
};

TEST_F(PublishHubOnFrameTimeTest, MaxRateHoldsFramesBackAndSequencesShowTheGaps) {
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  std::vector<uint64_t> seqs;
  std::thread reader([&] {
    v1::StreamScansRequest r;
    r.set_max_rate_hz(10);
    (void)c.WatchScans(
        r,
        [&](const v1::Scan& s) {
          seqs.push_back(s.sequence());
          return true;
        },
        absl::Seconds(20));
  });
  AwaitSubscribers(1);
  // 100 frames over one second at 100 Hz.
  for (int i = 1; i <= 100; ++i) {
    fake_clock_.Advance(absl::Milliseconds(10));
    PublishScan(i);
    absl::SleepFor(absl::Milliseconds(10));
  }
  hub_->CloseAll(absl::UnavailableError("test over"));
  reader.join();
  // About 10 frames in the second: at most one per 0.1 s grid slot (a
  // quarter slot early allowed), fewer when a write was still in flight as
  // a slot opened.
  EXPECT_GE(seqs.size(), 7u);
  EXPECT_LE(seqs.size(), 12u);
  // Never two frames less than half an interval (5 frames) apart.
  for (size_t i = 1; i < seqs.size(); ++i) EXPECT_GE(seqs[i] - seqs[i - 1], 5u) << i;
}

// The zero that stopped the robot is held back by a client's max_rate_hz
// right after a moving setpoint went out; no newer setpoint follows. The
// timer sends it at its slot: the client sees the robot stopped.
TEST_F(PublishHubOnFrameTimeTest, AHeldFrameIsSentAtItsSlotWhenNoNewerFrameComes) {
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  legd::Mutex mu;
  std::vector<double> speeds;
  std::thread reader([&] {
    v1::StreamVelocitySetpointsRequest r;
    r.set_max_rate_hz(5);
    (void)c.WatchVelocitySetpoints(
        r,
        [&](const v1::VelocitySetpoint& s) {
          legd::MutexLock l(&mu);
          speeds.push_back(s.linear_mps());
          return true;
        },
        absl::Seconds(20));
  });
  AwaitSubscribers(1, hub_->setpoints());
  const absl::Time until = absl::Now() + absl::Seconds(10);
  following::VelocitySetpoint moving;
  moving.linear_mps = 0.8;
  hub_->OnSetpoint(moving);
  const auto count = [&] {
    legd::MutexLock l(&mu);
    return speeds.size();
  };
  while (count() < 1 && absl::Now() < until) absl::SleepFor(absl::Milliseconds(2));
  ASSERT_EQ(count(), 1u);
  fake_clock_.Advance(absl::Milliseconds(10));
  hub_->OnSetpoint(following::VelocitySetpoint{});  // the stop: held, 190 ms early
  absl::SleepFor(absl::Milliseconds(50));
  EXPECT_EQ(count(), 1u) << "held back by the client's rate";
  // Its slot comes (a quarter interval early is allowed): the timer sends it.
  fake_clock_.Advance(absl::Milliseconds(150));
  while (count() < 2 && absl::Now() < until) absl::SleepFor(absl::Milliseconds(2));
  hub_->CloseAll(absl::UnavailableError("test over"));
  reader.join();
  legd::MutexLock l(&mu);
  ASSERT_EQ(speeds.size(), 2u);
  EXPECT_EQ(speeds.back(), 0);
}

// A wall-clock step does not stall a rate-limited stream: its slots run on
// the monotonic clock.
TEST_F(PublishHubOnFrameTimeTest, AWallClockStepBackDoesNotStallARateLimitedStream) {
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  std::atomic<int> got{0};
  std::thread reader([&] {
    v1::StreamScansRequest r;
    r.set_max_rate_hz(10);
    (void)c.WatchScans(
        r,
        [&](const v1::Scan&) {
          ++got;
          return true;
        },
        absl::Seconds(20));
  });
  AwaitSubscribers(1);
  PublishScan(1);
  const absl::Time until = absl::Now() + absl::Seconds(10);
  while (got < 1 && absl::Now() < until) absl::SleepFor(absl::Milliseconds(2));
  fake_clock_.StepWall(-absl::Hours(1));
  for (int i = 2; i <= 5; ++i) {
    fake_clock_.Advance(absl::Milliseconds(100));
    PublishScan(i);
    while (got < i && absl::Now() < until) absl::SleepFor(absl::Milliseconds(2));
  }
  hub_->CloseAll(absl::UnavailableError("test over"));
  reader.join();
  EXPECT_EQ(got.load(), 5);
}

TEST_F(PublishHubTest, AMaxRateEqualToTheScanRateKeepsEveryScanDespiteJitter) {
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  std::atomic<int> got{0};
  std::thread reader([&] {
    v1::StreamScansRequest r;
    r.set_max_rate_hz(20);
    (void)c.WatchScans(
        r, [&](const v1::Scan&) { return ++got > 0; }, absl::Seconds(20));
  });
  AwaitSubscribers(1);
  // 40 scans at 20 Hz, each alternately 2 ms early and late.
  for (int i = 1; i <= 40; ++i) {
    PublishScan(i);
    absl::SleepFor(absl::Milliseconds(i % 2 == 0 ? 48 : 52));
  }
  absl::SleepFor(absl::Milliseconds(100));
  hub_->CloseAll(absl::UnavailableError("test over"));
  reader.join();
  // Holding back every early scan would halve the rate to about 20.
  EXPECT_GE(got.load(), 32);
  EXPECT_LE(got.load(), 40);
}

TEST_F(PublishHubTest, FramesAreBuiltPerRequestedCoordinateFrame) {
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  v1::TrackFrame odom, base;
  std::thread a([&] {
    v1::StreamTracksRequest r;
    r.set_frame(v1::FRAME_ODOM);
    (void)c.WatchTracks(
        r,
        [&](const v1::TrackFrame& f) {
          odom = f;
          return false;
        },
        absl::Seconds(10));
  });
  std::thread b([&] {
    v1::StreamTracksRequest r;
    r.set_frame(v1::FRAME_BASE);
    (void)c.WatchTracks(
        r,
        [&](const v1::TrackFrame& f) {
          base = f;
          return false;
        },
        absl::Seconds(10));
  });
  const absl::Time until = absl::Now() + absl::Seconds(10);
  while (hub_->tracks().num_subscribers() < 2 && absl::Now() < until)
    absl::SleepFor(absl::Milliseconds(5));
  for (int i = 1; i <= 20 && (odom.tracks_size() == 0 || base.tracks_size() == 0); ++i) {
    PublishScan(i);
    absl::SleepFor(absl::Milliseconds(20));
  }
  a.join();
  b.join();
  // No odometry: the fixed frame is the sensor's and says so.
  EXPECT_EQ(odom.frame_id(), "laser");
  EXPECT_EQ(base.frame_id(), "base_link");
  ASSERT_EQ(base.tracks_size(), 1);
  EXPECT_EQ(base.tracks(0).id(), 7u);
  EXPECT_DOUBLE_EQ(base.tracks(0).x_m(), 2);
  EXPECT_NEAR(base.tracks(0).range_m(), std::hypot(2, 1), 1e-9);
  EXPECT_EQ(base.scan_sequence(), base.sequence());
}

// StreamTracks' range filter: each subscriber gets the people within its
// own range (each distinct filter is a variant built once per frame).
TEST_F(PublishHubTest, EachTracksSubscriberGetsThePeopleWithinItsRange) {
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  std::atomic<int> near_frames{0};
  std::atomic<int> near_tracks{0};
  std::atomic<int> far_tracks{0};
  std::thread a([&] {
    v1::StreamTracksRequest r;
    r.set_max_range_m(2.0);  // the person stands sqrt(5) m away
    (void)c.WatchTracks(
        r,
        [&](const v1::TrackFrame& f) {
          near_tracks += f.tracks_size();
          return ++near_frames < 3;
        },
        absl::Seconds(10));
  });
  std::thread b([&] {
    v1::StreamTracksRequest r;
    r.set_max_range_m(2.5);
    (void)c.WatchTracks(
        r,
        [&](const v1::TrackFrame& f) {
          far_tracks += f.tracks_size();
          return far_tracks.load() == 0;
        },
        absl::Seconds(10));
  });
  const absl::Time until = absl::Now() + absl::Seconds(10);
  while (hub_->tracks().num_subscribers() < 2 && absl::Now() < until)
    absl::SleepFor(absl::Milliseconds(5));
  for (int i = 1; i <= 40 && (near_frames.load() < 3 || far_tracks.load() == 0); ++i) {
    PublishScan(i);
    absl::SleepFor(absl::Milliseconds(20));
  }
  a.join();
  b.join();
  EXPECT_GE(near_frames.load(), 3);
  EXPECT_EQ(near_tracks.load(), 0) << "a person beyond the range was sent";
  EXPECT_GT(far_tracks.load(), 0) << "a person within the range was not sent";
  v1::StreamTracksRequest bad;
  bad.set_max_range_m(2000);
  const absl::Status s = c.WatchTracks(
      bad, [](const v1::TrackFrame&) { return true; }, absl::Seconds(5));
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  ASSERT_EQ(FieldViolationsOf(s).size(), 1u);
  EXPECT_EQ(FieldViolationsOf(s)[0].first, "max_range_m");
}

v1::TrackRegion Box(double x_min, double x_max, double y_min, double y_max) {
  v1::TrackRegion r;
  r.set_x_min_m(x_min);
  r.set_x_max_m(x_max);
  r.set_y_min_m(y_min);
  r.set_y_max_m(y_max);
  return r;
}

// StreamTracks' region filter: a box of the request's frame; each distinct
// box holds a numbered variant while a stream asks for it.
TEST_F(PublishHubTest, EachTracksSubscriberGetsThePeopleInsideItsRegion) {
  // The sensor stands at (10, 0) of the fixed frame, so the person at (2, 1)
  // of the sensor's frame is at (12, 1) of odom: a region is of its own
  // frame, not of the sensor's.
  const Rigid2 pose{10, 0, 0};
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  std::atomic<int> around_tracks{0};
  std::atomic<int> elsewhere_frames{0};
  std::atomic<int> elsewhere_tracks{0};
  std::atomic<int> unfiltered_tracks{0};
  std::thread a([&] {
    v1::StreamTracksRequest r;
    r.set_frame(v1::FRAME_ODOM);
    *r.mutable_region() = Box(11.5, 12.5, 0.5, 1.5);  // around the person
    (void)c.WatchTracks(
        r,
        [&](const v1::TrackFrame& f) {
          around_tracks += f.tracks_size();
          return around_tracks.load() == 0;
        },
        absl::Seconds(10));
  });
  std::thread b([&] {
    v1::StreamTracksRequest r;
    r.set_frame(v1::FRAME_ODOM);
    *r.mutable_region() = Box(1.5, 2.5, 0.5, 1.5);  // where it is in the sensor's frame
    (void)c.WatchTracks(
        r,
        [&](const v1::TrackFrame& f) {
          elsewhere_tracks += f.tracks_size();
          return ++elsewhere_frames < 3;
        },
        absl::Seconds(10));
  });
  // Beside them, a subscriber without a filter by place (a numbered
  // variant below the leased ones) still gets everyone.
  std::thread u([&] {
    v1::StreamTracksRequest r;
    r.set_frame(v1::FRAME_ODOM);
    (void)c.WatchTracks(
        r,
        [&](const v1::TrackFrame& f) {
          unfiltered_tracks += f.tracks_size();
          return unfiltered_tracks.load() == 0;
        },
        absl::Seconds(10));
  });
  AwaitSubscribers(3, hub_->tracks());
  EXPECT_EQ(hub_->track_filters_in_use(), 2u);
  for (int i = 1; i <= 40 && (elsewhere_frames.load() < 3 || around_tracks.load() == 0 ||
                              unfiltered_tracks.load() == 0);
       ++i) {
    PublishScan(i, 900, pose);
    absl::SleepFor(absl::Milliseconds(20));
  }
  u.join();
  EXPECT_GT(unfiltered_tracks.load(), 0);
  a.join();
  b.join();
  EXPECT_GT(around_tracks.load(), 0) << "a person inside the region was not sent";
  EXPECT_GE(elsewhere_frames.load(), 3);
  EXPECT_EQ(elsewhere_tracks.load(), 0) << "a person outside the region was sent";
  // The streams are over: their variants are free again.
  const absl::Time until = absl::Now() + absl::Seconds(10);
  while (hub_->track_filters_in_use() > 0 && absl::Now() < until)
    absl::SleepFor(absl::Milliseconds(5));
  EXPECT_EQ(hub_->track_filters_in_use(), 0u);

  v1::GetTracksRequest g;
  g.set_frame(v1::FRAME_ODOM);
  *g.mutable_region() = Box(11.5, 12.5, 0.5, 1.5);
  auto inside = c.GetTracks(g);
  ASSERT_TRUE(inside.ok()) << inside.status();
  EXPECT_EQ(inside->tracks_size(), 1);
  *g.mutable_region() = Box(1.5, 2.5, 0.5, 1.5);
  auto outside = c.GetTracks(g);
  ASSERT_TRUE(outside.ok()) << outside.status();
  EXPECT_EQ(outside->tracks_size(), 0);

  v1::StreamTracksRequest bad;
  *bad.mutable_region() = Box(1, 1, 0, 1);
  const absl::Status s = c.WatchTracks(
      bad, [](const v1::TrackFrame&) { return true; }, absl::Seconds(5));
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  ASSERT_EQ(FieldViolationsOf(s).size(), 1u);
  EXPECT_EQ(FieldViolationsOf(s)[0].first, "region.x_max_m");
}

TEST_F(PublishHubTest, BadRequestsAreRefusedNamingTheField) {
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  v1::StreamScansRequest r;
  r.set_max_rate_hz(-1);
  const absl::Status s = c.WatchScans(
      r, [](const v1::Scan&) { return true; }, absl::Seconds(5));
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("max_rate_hz"));
  v1::StreamTracksRequest t;
  t.set_frame(static_cast<v1::CoordinateFrame>(42));
  const absl::Status f = c.WatchTracks(
      t, [](const v1::TrackFrame&) { return true; }, absl::Seconds(5));
  EXPECT_EQ(f.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(f.message(), HasSubstr("frame"));
  auto lock = c.LockTarget(99);
  EXPECT_EQ(lock.status().code(), absl::StatusCode::kNotFound);
}

// A server-streaming call with raw request bytes, as any client could send;
// its final status.
grpc::Status RawStreamCall(const std::string& address, const std::string& method_name,
                           const std::string& bytes, const std::string& token = "") {
  auto channel = grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  const grpc::internal::RpcMethod method(method_name.c_str(),
                                         grpc::internal::RpcMethod::SERVER_STREAMING);
  grpc::Slice slice(bytes.data(), bytes.size());
  const grpc::ByteBuffer request(&slice, 1);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
  std::unique_ptr<grpc::ClientReader<grpc::ByteBuffer>> reader(
      grpc::internal::ClientReaderFactory<grpc::ByteBuffer>::Create(channel.get(), method, &context,
                                                                    request));
  grpc::ByteBuffer frame;
  while (reader->Read(&frame)) context.TryCancel();  // a stream that started: end it
  return reader->Finish();
}

const std::string kNotARequest("\x0f\x01", 2);  // a field tag of wire type 7

TEST_F(PublishHubTest, AStreamRequestThatIsNotOneIsRefused) {
  // The streams are raw methods that parse their own requests.
  for (const std::string method :
       {"/legd.v1.Perception/StreamScans", "/legd.v1.Perception/StreamLegClusters",
        "/legd.v1.Perception/StreamTracks", "/legd.v1.Following/StreamTargetLock",
        "/legd.v1.Following/StreamVelocitySetpoints"}) {
    const grpc::Status s = RawStreamCall(server_->listen_address(), method, kNotARequest);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << method;
    EXPECT_THAT(s.error_message(), HasSubstr("Request")) << method;
  }
}

TEST_F(PublishHubTest, StreamsNeedingATokenCheckItBeforeTheRequest) {
  TearDown();
  const std::string token = "0123456789abcdef-token";
  StartServer(AuthPolicy(token, true));
  const std::string scans = "/legd.v1.Perception/StreamScans";
  EXPECT_EQ(RawStreamCall(server_->listen_address(), scans, "").error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(RawStreamCall(server_->listen_address(), scans, kNotARequest).error_code(),
            grpc::StatusCode::UNAUTHENTICATED)
      << "who may call is decided before what they sent is read";
  EXPECT_EQ(RawStreamCall(server_->listen_address(), scans, kNotARequest, token).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(PublishHubTest, OversizedRequestsAreRefusedByTheTransport) {
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  // server.max_request_bytes is 64 KiB.
  const absl::Status s = c.EmergencyStop(std::string(100000, 'x'));
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted) << s;
  // Under the transport limit but over the field's: the robot stops anyway.
  const absl::Status t = c.EmergencyStop(std::string(1000, 'x'));
  EXPECT_EQ(t.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(t.message(), HasSubstr("reason"));
  EXPECT_TRUE(control_.snapshot.emergency_stop);
}

TEST_F(PublishHubTest, AConnectionMayHoldOnlySoManyStreams) {
  TearDown();
  StartServer(AuthPolicy(), 2);
  auto channel = grpc::CreateChannel(server_->listen_address(), grpc::InsecureChannelCredentials());
  auto stub = v1::Perception::NewStub(channel);
  grpc::ClientContext c1, c2, c3;
  auto s1 = stub->StreamScans(&c1, v1::StreamScansRequest());
  auto s2 = stub->StreamScans(&c2, v1::StreamScansRequest());
  AwaitSubscribers(2);
  auto s3 = stub->StreamScans(&c3, v1::StreamScansRequest());
  v1::Scan frame;
  EXPECT_FALSE(s3->Read(&frame));
  const grpc::Status st = s3->Finish();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(st.error_message(), HasSubstr("max_streams_per_connection"));
  // Another connection has its own allowance.
  client::LegdClient other(server_->listen_address(), absl::Seconds(5));
  std::thread t([&] {
    (void)other.WatchScans(
        v1::StreamScansRequest(), [](const v1::Scan&) { return false; }, absl::Seconds(10));
  });
  AwaitSubscribers(3);
  PublishScan(1);
  t.join();
  c1.TryCancel();
  c2.TryCancel();
  s1->Finish();
  s2->Finish();
}

TEST_F(PublishHubTest, ShutdownEndsStreamsWithUnavailable) {
  client::LegdClient c(server_->listen_address(), absl::Seconds(5));
  absl::Status end;
  std::thread t([&] {
    end = c.WatchVelocitySetpoints(
        v1::StreamVelocitySetpointsRequest(), [](const v1::VelocitySetpoint&) { return true; },
        absl::Seconds(20));
  });
  const absl::Time until = absl::Now() + absl::Seconds(10);
  while (hub_->setpoints().num_subscribers() < 1 && absl::Now() < until)
    absl::SleepFor(absl::Milliseconds(5));
  hub_->CloseAll(absl::UnavailableError("legd is shutting down"));
  t.join();
  EXPECT_EQ(end.code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(end.message(), HasSubstr("shutting down"));
}

// A subscriber or a command started while legd is down (restarting, or a
// connect gRPC 1.51 misreports as failed) reaches it once it listens,
// within the client's retries, instead of failing at once.
TEST_F(PublishHubTest, ClientsStartedWhileTheServerIsDownReachItWhenItComesUp) {
  const std::string address = server_->listen_address();
  server_->Shutdown(absl::Seconds(1));
  server_.reset();

  client::LegdClient c(address, absl::Seconds(5));
  std::atomic<bool> watch_done{false};
  absl::Status watch;
  int frames = 0;
  std::thread watcher([&] {
    watch = c.WatchScans(
        v1::StreamScansRequest(),
        [&](const v1::Scan&) {
          ++frames;
          return false;
        },
        absl::Seconds(10));
    watch_done = true;
  });
  absl::StatusOr<bool> following;
  std::thread command([&] { following = c.SetFollowing(true); });
  // Both have tried and found nothing listening by now.
  absl::SleepFor(absl::Milliseconds(300));
  StartServer(AuthPolicy(), 64, address);
  const absl::Time until = absl::Now() + absl::Seconds(10);
  for (uint64_t seq = 1; !watch_done && absl::Now() < until; ++seq) {
    PublishScan(seq);
    absl::SleepFor(absl::Milliseconds(20));
  }
  watcher.join();
  command.join();
  EXPECT_TRUE(watch.ok()) << watch;
  EXPECT_EQ(frames, 1);
  ASSERT_TRUE(following.ok()) << following.status();
  EXPECT_TRUE(*following);
}

TEST_F(PublishHubTest, ControlWithATokenNeedsItAndChangesNothingWithout) {
  TearDown();
  StartServer(AuthPolicy("0123456789abcdef-token", false));
  client::LegdClient anonymous(server_->listen_address(), absl::Seconds(5));
  EXPECT_EQ(anonymous.SetFollowing(true).status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(anonymous.LockTarget(7).status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(anonymous.ClearEmergencyStop().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(control_.calls.load(), 0) << "a refused call must not reach the controls";
  // Stopping needs no token.
  EXPECT_TRUE(anonymous.EmergencyStop("test").ok());
  EXPECT_TRUE(control_.snapshot.emergency_stop);
}

}  // namespace
}  // namespace legd::rpc
