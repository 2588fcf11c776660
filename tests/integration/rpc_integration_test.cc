// The streaming API of the real legd binary on the simulated robot, driven
// only through RPCs (the client library) and legctl: every RPC's happy path,
// load, a stalled subscriber, disconnects, auth, TLS and the e-stop path.

#include <signal.h>
#include <sys/stat.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "base/mutex.h"
#include "client/legd_client.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/time_util.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "gtest/gtest.h"
#include "server/model_store/model_file.h"
#include "tests/testing/daemon_process.h"
#include "tests/testing/subprocess.h"

namespace legd {
namespace {

using client::LegdClient;
using google::protobuf::util::TimeUtil;
using testing::DaemonProcess;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::RunCommand;

constexpr char kToken[] = "integration-test-token-0123456789";

absl::Time FromProto(const google::protobuf::Timestamp& t) {
  return absl::FromUnixNanos(TimeUtil::TimestampToNanoseconds(t));
}

class RpcIntegrationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir();
    ASSERT_FALSE(dir_.empty());
  }
  void TearDown() override {
    daemon_.reset();
    std::filesystem::remove_all(dir_);
  }
  // legd on the simulation with the heartbeat off and `args`.
  void Start(std::vector<std::string> args = {}) {
    const std::string config = absl::StrCat(dir_, "/quiet.textproto");
    std::ofstream(config) << "heartbeat { period_s: 0 }\n";
    args.insert(args.begin(), absl::StrCat("--config=", config));
    auto d = DaemonProcess::Start(dir_, args);
    ASSERT_TRUE(d.ok()) << d.status();
    daemon_ = std::move(*d);
  }
  std::string WriteToken(mode_t mode = 0600) {
    const std::string path = absl::StrCat(dir_, "/token");
    std::ofstream(path) << kToken << "\n";
    chmod(path.c_str(), mode);
    return path;
  }
  std::unique_ptr<LegdClient> Client(client::ConnectionOptions o = {}) {
    o.address = daemon_->grpc_address();
    o.timeout = absl::Seconds(5);
    auto c = LegdClient::Create(o);
    EXPECT_TRUE(c.ok()) << c.status();
    return c.ok() ? std::move(*c) : nullptr;
  }
  // The first confirmed track, waiting for the simulation to produce one.
  // A person seen confirmed in 10 frames is settled: a track just born on
  // clutter may end before the next call reaches the daemon.
  uint64_t AnyTrack(LegdClient& c) {
    uint64_t id = 0;
    absl::flat_hash_map<uint64_t, int> frames_confirmed;
    (void)c.WatchTracks(
        v1::StreamTracksRequest(),
        [&](const v1::TrackFrame& f) {
          for (const auto& t : f.tracks()) {
            if (t.state() == v1::TRACK_STATE_CONFIRMED && ++frames_confirmed[t.id()] >= 10)
              id = t.id();
          }
          return id == 0;
        },
        absl::Seconds(15));
    return id;
  }
  // Locks a confirmed track seen just before. A short-lived track can end
  // between the sighting and the call (NOT_FOUND, rightly); that is a race in
  // the test, not a fault, so it looks again, a bounded number of times.
  absl::StatusOr<v1::TargetLock> LockAnyTrack(LegdClient& c) {
    absl::StatusOr<v1::TargetLock> locked = absl::NotFoundError("no confirmed track seen");
    for (int attempt = 0; attempt < 5; ++attempt) {
      const uint64_t track = AnyTrack(c);
      if (track == 0) return absl::NotFoundError("the simulation produced no confirmed person");
      locked = c.LockTarget(track);
      if (locked.ok() || locked.status().code() != absl::StatusCode::kNotFound) return locked;
    }
    return locked;
  }

  std::string dir_;
  std::unique_ptr<DaemonProcess> daemon_;
};

TEST_F(RpcIntegrationTest, EveryRpcWorksAgainstTheSimulatedRobot) {
  Start();
  auto c = Client();
  // Streams: frames arrive in order, in the frame asked for, from one scan each.
  int scans = 0;
  uint64_t last = 0;
  ASSERT_TRUE(c->WatchScans(
                   v1::StreamScansRequest(),
                   [&](const v1::Scan& s) {
                     EXPECT_GT(s.sequence(), last);
                     last = s.sequence();
                     EXPECT_EQ(s.frame_id(), "laser");
                     EXPECT_EQ(s.ranges_m_size(), 900);
                     EXPECT_GT(s.angle_increment_rad(), 0);
                     return ++scans < 5;
                   },
                   absl::Seconds(15))
                  .ok());
  EXPECT_EQ(scans, 5);
  v1::StreamLegClustersRequest cr;
  cr.set_frame(v1::FRAME_BASE);
  cr.set_legs_only(true);
  int leg_frames = 0;
  ASSERT_TRUE(c->WatchLegClusters(
                   cr,
                   [&](const v1::LegClusterFrame& f) {
                     EXPECT_EQ(f.frame_id(), "base_link");
                     for (const auto& l : f.clusters()) {
                       EXPECT_TRUE(l.is_leg());
                       EXPECT_GE(l.num_points(), 3u);
                       EXPECT_GT(l.width_m(), 0);
                     }
                     return ++leg_frames < 5;
                   },
                   absl::Seconds(15))
                  .ok());
  EXPECT_EQ(leg_frames, 5);
  // Lock by id; the stream shows it; unknown ids are NOT_FOUND.
  auto locked = LockAnyTrack(*c);
  ASSERT_TRUE(locked.ok()) << locked.status();
  EXPECT_EQ(locked->state(), v1::LOCK_STATE_LOCKED);
  EXPECT_NE(locked->track_id(), 0u);
  EXPECT_EQ(c->LockTarget(987654).status().code(), absl::StatusCode::kNotFound);
  v1::TargetLock streamed;
  v1::StreamTargetLockRequest lr;
  lr.set_frame(v1::FRAME_ODOM);
  ASSERT_TRUE(c->WatchTargetLock(
                   lr,
                   [&](const v1::TargetLock& l) {
                     streamed = l;
                     return false;
                   },
                   absl::Seconds(10))
                  .ok());
  EXPECT_EQ(streamed.frame_id(), "odom");
  // The stream shows the lock: its LOCKED event, or (the simulated person
  // walked behind something meanwhile, as on a loaded CI host) what came
  // after it, for the same track.
  EXPECT_EQ(streamed.track_id(), locked->track_id());
  EXPECT_EQ(streamed.last_event().track_id(), locked->track_id());
  if (streamed.last_event().kind() != v1::LOCK_EVENT_KIND_LOCKED) {
    EXPECT_GE(streamed.last_event().number(), 2u) << "an event after the lock";
    EXPECT_NE(streamed.state(), v1::LOCK_STATE_LOCKED);
  }
  EXPECT_EQ(streamed.displacement_gate_m(), 0.5);
  // The same as snapshots.
  auto now = c->GetTargetLock(v1::FRAME_ODOM);
  ASSERT_TRUE(now.ok()) << now.status();
  EXPECT_EQ(now->frame_id(), "odom");
  EXPECT_EQ(now->track_id(), locked->track_id());
  v1::GetTracksRequest tr;
  tr.set_frame(v1::FRAME_BASE);
  tr.set_confirmed_only(true);
  auto tracks = c->GetTracks(tr);
  ASSERT_TRUE(tracks.ok()) << tracks.status();
  EXPECT_EQ(tracks->frame_id(), "base_link");
  EXPECT_GT(tracks->scan_sequence(), 0u);
  for (const auto& t : tracks->tracks()) EXPECT_EQ(t.state(), v1::TRACK_STATE_CONFIRMED);
  tr.set_max_range_m(1.5);
  tracks = c->GetTracks(tr);
  ASSERT_TRUE(tracks.ok()) << tracks.status();
  for (const auto& t : tracks->tracks()) EXPECT_LE(t.range_m(), 1.5);
  tr.set_max_range_m(-1);
  EXPECT_EQ(c->GetTracks(tr).status().code(), absl::StatusCode::kInvalidArgument);
  v1::StreamTracksRequest confirmed;
  confirmed.set_confirmed_only(true);
  int track_frames = 0;
  ASSERT_TRUE(c->WatchTracks(
                   confirmed,
                   [&](const v1::TrackFrame& f) {
                     for (const auto& t : f.tracks())
                       EXPECT_EQ(t.state(), v1::TRACK_STATE_CONFIRMED);
                     return ++track_frames < 10;
                   },
                   absl::Seconds(10))
                  .ok());

  // Following on: the wheels get non-zero setpoints; off: zero, DISABLED.
  ASSERT_TRUE(*c->SetFollowing(true));
  bool moved = false;
  ASSERT_TRUE(c->WatchVelocitySetpoints(
                   v1::StreamVelocitySetpointsRequest(),
                   [&](const v1::VelocitySetpoint& s) {
                     EXPECT_EQ(s.frame_id(), "base_link");
                     moved = std::abs(s.left_wheel_mps()) + std::abs(s.right_wheel_mps()) > 0.01;
                     return !moved;
                   },
                   absl::Seconds(10))
                  .ok());
  EXPECT_TRUE(moved) << "following a locked person never moved the wheels";
  EXPECT_FALSE(*c->SetFollowing(false));
  v1::VelocitySetpoint off;
  ASSERT_TRUE(c->WatchVelocitySetpoints(
                   v1::StreamVelocitySetpointsRequest(),
                   [&](const v1::VelocitySetpoint& s) {
                     off = s;
                     return s.limit_reason() != v1::LIMIT_REASON_DISABLED;
                   },
                   absl::Seconds(5))
                  .ok());
  EXPECT_EQ(off.limit_reason(), v1::LIMIT_REASON_DISABLED);
  EXPECT_EQ(off.linear_mps(), 0);

  // Release, e-stop and clear.
  auto released = c->ReleaseTarget();
  ASSERT_TRUE(released.ok());
  EXPECT_EQ(released->state(), v1::LOCK_STATE_UNLOCKED);
  EXPECT_EQ(released->last_event().kind(), v1::LOCK_EVENT_KIND_RELEASED);
  ASSERT_TRUE(c->EmergencyStop("integration test").ok());
  auto status = c->GetStatus();
  ASSERT_TRUE(status.ok());
  EXPECT_TRUE(status->following().emergency_stop());
  ASSERT_TRUE(c->ClearEmergencyStop().ok());
  status = c->GetStatus();
  ASSERT_TRUE(status.ok());
  EXPECT_FALSE(status->following().emergency_stop());
  EXPECT_GT(status->pipeline().scans_total(), 10u);
  EXPECT_NEAR(status->pipeline().scan_rate_hz(), 20, 3);
  EXPECT_EQ(status->pipeline().classifier(), "default");
  EXPECT_EQ(status->streams_size(), 5);
  for (const auto& s : status->streams()) EXPECT_GT(s.frames_published_total(), 0u) << s.rpc();
}

TEST_F(RpcIntegrationTest, LegctlDrivesEveryCommandWithScriptFriendlyExitCodes) {
  Start();
  const auto legctl = [&](std::vector<std::string> args) {
    args.insert(args.begin(),
                {testing::BinaryPath("legctl"), "--address=" + daemon_->grpc_address()});
    return RunCommand(args, dir_);
  };
  for (const std::string what : {"scans", "clusters", "tracks", "target", "setpoints"}) {
    const auto r = legctl({"watch", what, "--json", "--count=3"});
    ASSERT_EQ(r.exit_code, 0) << what << ": " << r.err;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3) << what << ":\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr("\"scan_sequence\":")) << what;
  }
  const auto text = legctl({"watch", "tracks", "--count=2", "--frame=odom"});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("people"));
  auto c = Client();
  const uint64_t track = AnyTrack(*c);
  ASSERT_NE(track, 0u);
  const auto lock = legctl({"lock", std::to_string(track)});
  EXPECT_EQ(lock.exit_code, 0) << lock.err;
  EXPECT_THAT(lock.out, HasSubstr(absl::StrCat("LOCKED track ", track)));
  EXPECT_EQ(legctl({"lock", "987654"}).exit_code, 1);
  EXPECT_EQ(legctl({"lock", "abc"}).exit_code, 2);
  EXPECT_EQ(legctl({"watch", "nothing"}).exit_code, 2);
  EXPECT_EQ(legctl({"watch", "scans", "--max_rate_hz=-1", "--count=1"}).exit_code, 1);
  const auto missing = legctl({"--json", "lock", "987654"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.out, HasSubstr("{\"error\":{\"code\":\"NOT_FOUND\""));
  const auto follow = legctl({"--json", "follow", "on"});
  EXPECT_EQ(follow.exit_code, 0) << follow.err;
  EXPECT_EQ(follow.out, "{\"following\":true}\n");
  const auto estop = legctl({"--json", "estop", "testing"});
  EXPECT_EQ(estop.exit_code, 0) << estop.err;
  EXPECT_THAT(estop.out, HasSubstr("\"emergency_stop\":true"));
  EXPECT_THAT(estop.out, HasSubstr("\"reason\":\"legctl: testing\""));
  EXPECT_EQ(legctl({"estop", "clear"}).exit_code, 0);
  EXPECT_EQ(legctl({"follow", "off"}).exit_code, 0);
  const auto rel = legctl({"release"});
  EXPECT_EQ(rel.exit_code, 0) << rel.err;
  EXPECT_THAT(rel.out, HasSubstr("UNLOCKED"));
  const auto snapshot = legctl({"--json", "tracks", "--confirmed_only", "--frame=base"});
  EXPECT_EQ(snapshot.exit_code, 0) << snapshot.err;
  EXPECT_THAT(snapshot.out, HasSubstr("\"frame_id\":\"base_link\""));
  const auto target = legctl({"target"});
  EXPECT_EQ(target.exit_code, 0) << target.err;
  EXPECT_THAT(target.out, HasSubstr("UNLOCKED"));
  EXPECT_EQ(legctl({"tracks", "--max_range_m=-2"}).exit_code, 1);
  const auto in_front = legctl({"--json", "tracks", "--frame=base", "--region=0,30,-15,15"});
  EXPECT_EQ(in_front.exit_code, 0) << in_front.err;
  EXPECT_THAT(in_front.out, HasSubstr("\"frame_id\":\"base_link\""));
  EXPECT_EQ(legctl({"tracks", "--region=0,3"}).exit_code, 2) << "not four numbers: a usage error";
  const auto empty_box = legctl({"--json", "tracks", "--region=3,0,-1,1"});
  EXPECT_EQ(empty_box.exit_code, 1) << "the daemon refuses an empty box";
  EXPECT_THAT(empty_box.out, HasSubstr("region.x_max_m"));
  EXPECT_EQ(legctl({"model", "swap"}).exit_code, 2);
  EXPECT_EQ(legctl({"model", "reload", dir_ + "/none.legmodel"}).exit_code, 1);
  const auto st = legctl({"status"});
  EXPECT_EQ(st.exit_code, 0);
  EXPECT_THAT(st.out, HasSubstr("StreamTracks"));
  EXPECT_THAT(st.out, HasSubstr("pipeline"));
}

// Legs classified in the next `frames` cluster frames of scans after
// `after_scan` (-1: if the stream fails or ends short).
int LegsInNextFrames(LegdClient& c, int frames, uint64_t after_scan = 0) {
  int legs = 0, seen = 0;
  v1::StreamLegClustersRequest r;
  r.set_legs_only(true);
  const absl::Status s = c.WatchLegClusters(
      r,
      [&](const v1::LegClusterFrame& f) {
        if (f.scan_sequence() <= after_scan) return true;  // processed before the swap
        legs += f.clusters_size();
        return ++seen < frames;
      },
      absl::Seconds(15));
  return s.ok() && seen == frames ? legs : -1;
}

// A model swapped while legd runs: GetStatus names it, the clusters show
// it, and what does not load is refused with the running model kept.
TEST_F(RpcIntegrationTest, ReloadModelSwapsTheRunningModel) {
  Start();
  auto c = Client();
  ASSERT_GT(LegsInNextFrames(*c, 20), 0);
  auto blind = model_store::BuiltInLegModel(v1::CLASSIFIER_KIND_DEFAULT);
  ASSERT_TRUE(blind.ok());
  blind->set_r_squared(-1e6);  // takes nothing for a leg
  const std::string path = dir_ + "/site.legmodel";
  ASSERT_TRUE(model_store::WriteLegModelFile(path, *blind).ok());
  auto r = c->ReloadModel(path);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->classifier(), "default");
  EXPECT_EQ(r->model(), path);
  auto st = c->GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_EQ(st->pipeline().model(), path);
  EXPECT_EQ(LegsInNextFrames(*c, 20, st->pipeline().scans_total()), 0);

  EXPECT_EQ(c->ReloadModel(dir_ + "/none.legmodel").status().code(), absl::StatusCode::kNotFound);
  st = c->GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_EQ(st->pipeline().model(), path);
  // legctl: the same file again, now holding the shipped model.
  ASSERT_TRUE(model_store::WriteLegModelFile(
                  path, *model_store::BuiltInLegModel(v1::CLASSIFIER_KIND_DEFAULT))
                  .ok());
  const auto reload =
      RunCommand({testing::BinaryPath("legctl"), "--address=" + daemon_->grpc_address(), "--json",
                  "model", "reload"},
                 dir_);
  EXPECT_EQ(reload.exit_code, 0) << reload.err;
  EXPECT_EQ(reload.out, absl::StrCat("{\"classifier\":\"default\",\"model\":\"", path, "\"}\n"));
  EXPECT_GT(LegsInNextFrames(*c, 20), 0);
}

TEST_F(RpcIntegrationTest, ThirtyTwoSubscribersOnEveryStreamAreAllServed) {
  Start();
  constexpr int kClients = 32;
  constexpr absl::Duration kRun = absl::Seconds(10);
  struct Counts {
    std::atomic<int> scans{0}, clusters{0}, tracks{0}, lock{0}, setpoints{0};
    std::atomic<int> errors{0};
  };
  std::vector<Counts> counts(kClients);
  std::vector<std::unique_ptr<LegdClient>> clients;
  for (int i = 0; i < kClients; ++i) clients.push_back(Client());
  std::vector<std::thread> threads;
  for (int i = 0; i < kClients; ++i) {
    LegdClient* c = clients[i].get();
    Counts* n = &counts[i];
    const auto check = [n](const absl::Status& s) {
      if (!s.ok()) ++n->errors;
    };
    threads.emplace_back([=] {
      check(c->WatchScans(
          {}, [n](const v1::Scan&) { return ++n->scans > 0; }, kRun));
    });
    threads.emplace_back([=] {
      check(c->WatchLegClusters(
          {}, [n](const v1::LegClusterFrame&) { return ++n->clusters > 0; }, kRun));
    });
    threads.emplace_back([=] {
      check(c->WatchTracks(
          {}, [n](const v1::TrackFrame&) { return ++n->tracks > 0; }, kRun));
    });
    threads.emplace_back([=] {
      check(c->WatchTargetLock(
          {}, [n](const v1::TargetLock&) { return ++n->lock > 0; }, kRun));
    });
    threads.emplace_back([=] {
      check(c->WatchVelocitySetpoints(
          {}, [n](const v1::VelocitySetpoint&) { return ++n->setpoints > 0; }, kRun));
    });
  }
  for (auto& t : threads) t.join();
  // 20 Hz for 10 s is 200 frames per stream; stream start-up and the end of
  // the window cost a few.
  for (int i = 0; i < kClients; ++i) {
    EXPECT_EQ(counts[i].errors.load(), 0) << "client " << i;
    EXPECT_GE(counts[i].scans.load(), 160) << "client " << i;
    EXPECT_GE(counts[i].clusters.load(), 160) << "client " << i;
    EXPECT_GE(counts[i].tracks.load(), 160) << "client " << i;
    EXPECT_GE(counts[i].lock.load(), 160) << "client " << i;
    // Setpoints are published when they change; while not following, each
    // scan still brings a new one.
    EXPECT_GE(counts[i].setpoints.load(), 160) << "client " << i;
  }
  // The server learns of each cancellation asynchronously: every stream is
  // gone within a bounded time, not at the instant the clients return.
  const absl::Time give_up = absl::Now() + absl::Seconds(5);
  absl::StatusOr<v1::GetStatusResponse> status;
  while (true) {
    status = clients[0]->GetStatus();
    ASSERT_TRUE(status.ok()) << status.status();
    uint32_t left = 0;
    for (const auto& s : status->streams()) left += s.subscribers();
    if (left == 0 || absl::Now() > give_up) break;
    absl::SleepFor(absl::Milliseconds(20));
  }
  for (const auto& s : status->streams()) EXPECT_EQ(s.subscribers(), 0u) << s.rpc();
}

TEST_F(RpcIntegrationTest, AStalledSubscriberDoesNotSlowTheOthers) {
  Start();
  // Never reads: its frames back up in its own slot only.
  auto channel = grpc::CreateChannel(daemon_->grpc_address(), grpc::InsecureChannelCredentials());
  auto stub = v1::Perception::NewStub(channel);
  grpc::ClientContext stalled_ctx;
  auto stalled = stub->StreamScans(&stalled_ctx, v1::StreamScansRequest());
  auto c = Client();
  std::vector<uint64_t> seqs;
  ASSERT_TRUE(c->WatchScans(
                   {},
                   [&](const v1::Scan& s) {
                     seqs.push_back(s.sequence());
                     return true;
                   },
                   absl::Seconds(5))
                  .ok());
  ASSERT_GE(seqs.size(), 90u) << "20 Hz for 5 s is 100 scans";
  EXPECT_LE(seqs.back() - seqs.front() + 1 - seqs.size(), 3u) << "the reader missed frames";
  auto st = c->GetStatus();
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->streams(0).rpc(), "StreamScans");
  // The stalled stream is still open (the reader's own may not be closed yet).
  EXPECT_GE(st->streams(0).subscribers(), 1u);
  stalled_ctx.TryCancel();
}

TEST_F(RpcIntegrationTest, ClientsDisconnectingMidStreamLeaveNothingBehind) {
  Start();
  for (int round = 0; round < 3; ++round) {
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i) {
      threads.emplace_back([this, i] {
        auto c = Client();
        int n = 0;
        // Cancel after a few frames, from the reading side.
        (void)c->WatchTracks(
            {}, [&](const v1::TrackFrame&) { return ++n < 2 + i; }, absl::Seconds(10));
      });
    }
    // And one that drops its channel with a stream open.
    {
      auto channel =
          grpc::CreateChannel(daemon_->grpc_address(), grpc::InsecureChannelCredentials());
      auto stub = v1::Perception::NewStub(channel);
      grpc::ClientContext ctx;
      auto reader = stub->StreamScans(&ctx, v1::StreamScansRequest());
      v1::Scan s;
      ASSERT_TRUE(reader->Read(&s));
      ctx.TryCancel();
    }
    for (auto& t : threads) t.join();
  }
  auto c = Client();
  const absl::Time until = absl::Now() + absl::Seconds(10);
  uint32_t open = 1;
  while (open > 0 && absl::Now() < until) {
    auto st = c->GetStatus();
    ASSERT_TRUE(st.ok()) << st.status();
    open = 0;
    for (const auto& s : st->streams()) open += s.subscribers();
    absl::SleepFor(absl::Milliseconds(50));
  }
  EXPECT_EQ(open, 0u);
  EXPECT_EQ(*c->CheckHealth(), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST_F(RpcIntegrationTest, ControlNeedsTheTokenAndAFailedCallChangesNothing) {
  Start({absl::StrCat("--auth_token_file=", WriteToken())});
  auto anonymous = Client();
  const uint64_t track = AnyTrack(*anonymous);
  ASSERT_NE(track, 0u);
  EXPECT_EQ(anonymous->SetFollowing(true).status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(anonymous->LockTarget(track).status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(anonymous->ReloadModel("").status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_TRUE(anonymous->GetTracks(v1::GetTracksRequest()).ok())
      << "snapshots are read, open by default";
  {
    // Feeding scans is control too: refused before anything else is looked at.
    auto stub = v1::Perception::NewStub(
        grpc::CreateChannel(daemon_->grpc_address(), grpc::InsecureChannelCredentials()));
    grpc::ClientContext ctx;
    v1::PublishScansResponse reply;
    auto writer = stub->PublishScans(&ctx, &reply);
    writer->WritesDone();
    EXPECT_EQ(writer->Finish().error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }
  const std::string wrong_file = absl::StrCat(dir_, "/wrong");
  std::ofstream(wrong_file) << "not-the-token-but-long-enough\n";
  client::ConnectionOptions wrong_opts;
  wrong_opts.token_file = wrong_file;
  auto wrong = Client(wrong_opts);
  const auto denied = wrong->SetFollowing(true);
  EXPECT_EQ(denied.status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_THAT(denied.status().message(), ::testing::Not(HasSubstr(kToken)));
  auto st = anonymous->GetStatus();
  ASSERT_TRUE(st.ok());
  EXPECT_FALSE(st->following().following_enabled()) << "a refused call changed the daemon";
  EXPECT_EQ(st->following().lock_state(), v1::LOCK_STATE_UNLOCKED);
  // Stopping needs no token; clearing does.
  EXPECT_TRUE(anonymous->EmergencyStop("anyone may stop").ok());
  EXPECT_EQ(anonymous->ClearEmergencyStop().code(), absl::StatusCode::kUnauthenticated);
  client::ConnectionOptions good_opts;
  good_opts.token_file = absl::StrCat(dir_, "/token");
  auto good = Client(good_opts);
  EXPECT_TRUE(good->ClearEmergencyStop().ok());
  EXPECT_EQ(good->ReloadModel("")->model(), "built-in");
  EXPECT_TRUE(*good->SetFollowing(true));
  auto locked = LockAnyTrack(*good);
  EXPECT_TRUE(locked.ok()) << locked.status();
  // legctl says so in its exit code: 4 for not authorised.
  const auto r = RunCommand({testing::BinaryPath("legctl"),
                             absl::StrCat("--address=", daemon_->grpc_address()), "follow", "off"},
                            dir_);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.err, HasSubstr("token"));
  const auto ok = RunCommand(
      {testing::BinaryPath("legctl"), absl::StrCat("--address=", daemon_->grpc_address()),
       absl::StrCat("--token_file=", dir_, "/token"), "follow", "off"},
      dir_);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  // The token never reaches the log.
  daemon_->process().Signal(SIGTERM);
  daemon_->process().Wait(absl::Seconds(5));
  EXPECT_THAT(daemon_->process().Stderr() + daemon_->process().Stdout(),
              ::testing::Not(HasSubstr(kToken)));
}

TEST_F(RpcIntegrationTest, AWorldReadableTokenFileStopsStartUp) {
  const std::string token = WriteToken(0644);
  const std::string config = absl::StrCat(dir_, "/quiet.textproto");
  std::ofstream(config) << "heartbeat { period_s: 0 }\n";
  auto d = DaemonProcess::Start(
      dir_, {absl::StrCat("--config=", config), absl::StrCat("--auth_token_file=", token)});
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(d.status().message(), HasSubstr("chmod 600"));
}

TEST_F(RpcIntegrationTest, AnEmergencyStopFromASecondClientZeroesTheWheelsWithinOneScanPeriod) {
  Start({absl::StrCat("--config=", testing::SourceDir(), "/deploy/demo.textproto")});
  auto watcher = Client();
  auto stopper = Client();
  std::atomic<bool> moving{false};
  absl::Time requested = absl::InfiniteFuture();
  legd::Mutex mu;
  v1::VelocitySetpoint first_zero;
  std::thread watch([&] {
    (void)watcher->WatchVelocitySetpoints(
        {},
        [&](const v1::VelocitySetpoint& s) {
          if (std::abs(s.linear_mps()) + std::abs(s.angular_radps()) > 0.01) moving = true;
          legd::MutexLock l(&mu);
          if (requested != absl::InfiniteFuture() &&
              s.limit_reason() == v1::LIMIT_REASON_EMERGENCY_STOP) {
            first_zero = s;
            return false;
          }
          return true;
        },
        absl::Seconds(30));
  });
  const absl::Time until = absl::Now() + absl::Seconds(20);
  while (!moving && absl::Now() < until) absl::SleepFor(absl::Milliseconds(10));
  ASSERT_TRUE(moving) << "the demo robot never moved";
  {
    legd::MutexLock l(&mu);
    requested = absl::Now();
  }
  ASSERT_TRUE(stopper->EmergencyStop("second client").ok());
  watch.join();
  EXPECT_EQ(first_zero.linear_mps(), 0);
  EXPECT_EQ(first_zero.left_wheel_mps(), 0);
  EXPECT_EQ(first_zero.right_wheel_mps(), 0);
  // The daemon decided the zero within one scan period (50 ms at 20 Hz) of
  // the request (same host, same clock).
  const absl::Duration delay = FromProto(first_zero.time()) - requested;
  EXPECT_LT(delay, absl::Milliseconds(50)) << absl::FormatDuration(delay);
  auto lock = stopper->GetStatus();
  ASSERT_TRUE(lock.ok());
  EXPECT_EQ(lock->following().limit_reason(), v1::LIMIT_REASON_EMERGENCY_STOP);
}

TEST_F(RpcIntegrationTest, StaleScansZeroTheWheelsWithinTwoScanPeriods) {
  // An emulated R2000 seeing the crossing scenario, in its own process so
  // the test can freeze it: the scans stop mid-stream, as with a cable pull.
  const std::string ready = absl::StrCat(dir_, "/emulator.json");
  testing::Subprocess emulator({testing::BinaryPath("r2000-emulator"), "--scenario=crossing",
                                absl::StrCat("--ready_file=", ready)},
                               dir_);
  std::string port;
  for (int i = 0; i < 500 && port.empty(); ++i) {
    const std::string json = testing::ReadFile(ready);
    if (auto p = json.find(": "); p != std::string::npos)
      port = json.substr(p + 2, json.find('}') - p - 2);
    absl::SleepFor(absl::Milliseconds(10));
  }
  ASSERT_FALSE(port.empty()) << emulator.Stderr();
  const std::string config = absl::StrCat(dir_, "/follow.textproto");
  std::ofstream(config)
      << "heartbeat { period_s: 0 }\n"
         "following { enabled_on_start: true lock { lock_on_start: LOCK_ON_START_NEAREST } }\n";
  auto d = DaemonProcess::Start(dir_, {absl::StrCat("--config=", config), "--motors=none",
                                       absl::StrCat("--lidar=r2000://127.0.0.1:", port,
                                                    "?scan_frequency_hz=20&samples_per_scan=900")});
  ASSERT_TRUE(d.ok()) << d.status();
  daemon_ = std::move(*d);
  auto c = Client();
  v1::VelocitySetpoint last_fresh, zero;
  bool frozen = false;
  ASSERT_TRUE(c->WatchVelocitySetpoints(
                   {},
                   [&](const v1::VelocitySetpoint& s) {
                     const bool moving =
                         std::abs(s.linear_mps()) + std::abs(s.angular_radps()) > 0.01;
                     if (!frozen) {
                       if (moving && s.limit_reason() != v1::LIMIT_REASON_STALE_SCAN) {
                         // Following: freeze the sensor right after this scan.
                         last_fresh = s;
                         emulator.Signal(SIGSTOP);
                         frozen = true;
                       }
                       return true;
                     }
                     if (s.limit_reason() == v1::LIMIT_REASON_STALE_SCAN) {
                       zero = s;
                       return false;
                     }
                     last_fresh = s;  // a scan already on its way when the sensor froze
                     return true;
                   },
                   absl::Seconds(30))
                  .ok());
  emulator.Signal(SIGCONT);
  ASSERT_TRUE(frozen) << "the robot never started following";
  ASSERT_EQ(zero.limit_reason(), v1::LIMIT_REASON_STALE_SCAN);
  EXPECT_EQ(zero.left_wheel_mps(), 0);
  EXPECT_EQ(zero.right_wheel_mps(), 0);
  // From the last scan's setpoint (its scan's last beam) to the zero: at
  // most two scan periods of 50 ms.
  const absl::Duration gap = FromProto(zero.time()) - FromProto(last_fresh.time());
  std::printf("stale scan: zero %.1f ms after the last scan's setpoint\n",
              absl::ToDoubleMilliseconds(gap));
  EXPECT_LE(gap, absl::Milliseconds(100)) << absl::FormatDuration(gap);
  EXPECT_GT(gap, absl::Milliseconds(50)) << "zeroed before a scan was even late";
}

// A CA, a server certificate for 127.0.0.1 and a client certificate, made
// with the openssl command line in `dir`.
std::string GrpcDetail(const v1::GetStatusResponse& st) {
  for (const auto& c : st.components()) {
    if (c.name() == "grpc_server") return c.detail();
  }
  return "";
}

void MakeCertificates(const std::string& dir) {
  const auto run = [&](std::vector<std::string> argv) {
    const auto r = RunCommand(argv, dir);
    ASSERT_EQ(r.exit_code, 0) << argv[1] << ": " << r.err;
  };
  const auto f = [&](const std::string& name) { return absl::StrCat(dir, "/", name); };
  const std::vector<std::string> ec = {"-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
                                       "-nodes"};
  auto req = [&](std::vector<std::string> head, const std::vector<std::string>& tail) {
    head.insert(head.end(), ec.begin(), ec.end());
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  };
  run(req({"/usr/bin/openssl", "req", "-x509"}, {"-keyout", f("ca.key"), "-out", f("ca.pem"),
                                                 "-days", "2", "-subj", "/CN=legd test CA"}));
  std::ofstream(f("server.ext")) << "subjectAltName=IP:127.0.0.1,DNS:localhost\n";
  for (const std::string who : {"server", "client"}) {
    run(req({"/usr/bin/openssl", "req"},
            {"-keyout", f(who + ".key"), "-out", f(who + ".csr"), "-subj", "/CN=legd " + who}));
    std::vector<std::string> sign = {"/usr/bin/openssl",
                                     "x509",
                                     "-req",
                                     "-in",
                                     f(who + ".csr"),
                                     "-CA",
                                     f("ca.pem"),
                                     "-CAkey",
                                     f("ca.key"),
                                     "-CAcreateserial",
                                     "-out",
                                     f(who + ".pem"),
                                     "-days",
                                     "2"};
    if (who == "server") {
      sign.push_back("-extfile");
      sign.push_back(f("server.ext"));
    }
    run(sign);
  }
}

TEST_F(RpcIntegrationTest, TlsOnlyAndMutualTls) {
  MakeCertificates(dir_);
  const std::string d = dir_ + "/";
  Start({"--tls_cert_file=" + d + "server.pem", "--tls_key_file=" + d + "server.key"});
  // Plaintext is not served when TLS is configured.
  LegdClient plain(daemon_->grpc_address(), absl::Seconds(2));
  EXPECT_FALSE(plain.GetStatus().ok());
  client::ConnectionOptions tls;
  tls.tls_ca_file = d + "ca.pem";
  auto c = Client(tls);
  auto st = c->GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_THAT(GrpcDetail(*st), HasSubstr("(TLS)"));
  EXPECT_TRUE(c->SetFollowing(false).ok());
  const auto legctl =
      RunCommand({testing::BinaryPath("legctl"), "--address=" + daemon_->grpc_address(),
                  "--tls_ca_file=" + d + "ca.pem", "health"},
                 dir_);
  EXPECT_EQ(legctl.exit_code, 0) << legctl.err;
  // Protocol versions, with OpenSSL's own client: TLS 1.0 and 1.1 get no
  // cipher, 1.2 and 1.3 do.
  const auto handshake = [&](const std::string& version) {
    const auto r = RunCommand({"/bin/sh", "-c",
                               "echo | openssl s_client -connect " + daemon_->grpc_address() +
                                   " -" + version + " -alpn h2 -CAfile " + d + "ca.pem 2>&1"},
                              dir_, absl::Seconds(20));
    return r.out;
  };
  for (const char* old_version : {"tls1", "tls1_1"}) {
    EXPECT_THAT(handshake(old_version), HasSubstr("Cipher is (NONE)")) << old_version;
  }
  for (const char* version : {"tls1_2", "tls1_3"}) {
    const std::string out = handshake(version);
    EXPECT_THAT(out, Not(HasSubstr("Cipher is (NONE)"))) << version << "\n" << out;
    EXPECT_THAT(out, HasSubstr("Verify return code: 0 (ok)")) << version;
  }
  daemon_.reset();

  Start({"--tls_cert_file=" + d + "server.pem", "--tls_key_file=" + d + "server.key",
         "--tls_client_ca_file=" + d + "ca.pem"});
  auto no_cert = Client(tls);
  EXPECT_FALSE(no_cert->GetStatus().ok()) << "mutual TLS let a client without a certificate in";
  client::ConnectionOptions mtls = tls;
  mtls.tls_cert_file = d + "client.pem";
  mtls.tls_key_file = d + "client.key";
  auto with_cert = Client(mtls);
  auto st2 = with_cert->GetStatus();
  ASSERT_TRUE(st2.ok()) << st2.status();
  EXPECT_THAT(GrpcDetail(*st2), HasSubstr("mutual TLS"));
}

TEST_F(RpcIntegrationTest, HalfATlsConfigurationIsAConfigError) {
  const auto r = RunCommand(
      {testing::BinaryPath("legd"), "--tls_cert_file=/tmp/x.pem", "--print_config"}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("tls_key_file"));
}

// A scan of a wall 3 m away all round, acquired at `t`, to feed an ingest source.
v1::PublishScansRequest WallScan(absl::Time t) {
  v1::PublishScansRequest r;
  auto* scan = r.mutable_scan();
  const int64_t ns = absl::ToUnixNanos(t);
  scan->mutable_acquisition_time()->set_seconds(ns / 1000000000);
  scan->mutable_acquisition_time()->set_nanos(static_cast<int32_t>(ns % 1000000000));
  scan->set_angle_min_rad(-1.5);
  scan->set_angle_increment_rad(0.01);
  scan->set_range_max_m(20);
  for (int b = 0; b < 300; ++b) scan->add_ranges_m(3.0f);
  return r;
}

}  // namespace
// A feeder that heard its call end may feed again at once: the feed is
// free before the call's status goes out (before, a client that reconnected
// at once could be refused as "another client").
TEST_F(RpcIntegrationTest, AFeederThatHeardTheEndMayFeedAgainAtOnce) {
  Start({"--lidar=ingest://bench", "--motors=none"});
  auto stub = v1::Perception::NewStub(
      grpc::CreateChannel(daemon_->grpc_address(), grpc::InsecureChannelCredentials()));
  const absl::Time t0 = absl::Now();
  for (int i = 0; i < 30; ++i) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    v1::PublishScansResponse reply;
    auto writer = stub->PublishScans(&ctx, &reply);
    ASSERT_TRUE(writer->Write(WallScan(t0 + absl::Milliseconds(50 * i))));
    writer->WritesDone();
    const grpc::Status st = writer->Finish();
    ASSERT_TRUE(st.ok()) << "call " << i << ": " << st.error_message();
    EXPECT_EQ(reply.scans_accepted(), 1u);
  }
}

// The Perception service's health follows its source: NOT_SERVING while
// no LiDAR delivers (an ingest source with no feeder), SERVING while one
// does, NOT_SERVING again once the feed ends; the daemon serves throughout.
TEST_F(RpcIntegrationTest, PerceptionHealthFollowsTheSource) {
  using Health = grpc::health::v1::HealthCheckResponse;
  Start({"--lidar=ingest://bench", "--motors=none"});
  client::LegdClient c(daemon_->grpc_address(), absl::Seconds(5));
  const auto perception = [&] {
    return c.CheckHealth(v1::Perception::service_full_name()).value_or(Health::UNKNOWN);
  };
  // Bounded: the source's state reaches health from its own thread.
  const auto await_perception = [&](Health::ServingStatus want) {
    for (int i = 0; i < 500 && perception() != want; ++i) absl::SleepFor(absl::Milliseconds(10));
    return perception() == want;
  };
  EXPECT_EQ(*c.CheckHealth(), Health::SERVING);
  EXPECT_EQ(*c.CheckHealth(v1::Daemon::service_full_name()), Health::SERVING);
  EXPECT_EQ(perception(), Health::NOT_SERVING) << "no feeder yet: no LiDAR data";
  auto stub = v1::Perception::NewStub(
      grpc::CreateChannel(daemon_->grpc_address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  v1::PublishScansResponse reply;
  auto writer = stub->PublishScans(&ctx, &reply);
  ASSERT_TRUE(writer->Write(WallScan(absl::Now())));
  EXPECT_TRUE(await_perception(Health::SERVING)) << "fed";
  writer->WritesDone();
  ASSERT_TRUE(writer->Finish().ok());
  EXPECT_TRUE(await_perception(Health::NOT_SERVING)) << "the feed ended";
  EXPECT_EQ(*c.CheckHealth(v1::Daemon::service_full_name()), Health::SERVING);
}

}  // namespace legd
