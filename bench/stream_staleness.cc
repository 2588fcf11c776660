// How stale do frames get for a client that reads slower than legd
// publishes? Runs the real publish hub and Perception service on a loopback
// gRPC server, publishes scans at the scan rate, and reads them with a slow
// client under several channel settings; prints the median and p95 age of
// the frames it gets (receive time minus the daemon's publish_time).
//
//   legd-stream-staleness [--seconds=10] [--beams=900] [--publish_hz=20] [--client_hz=5]

#include <algorithm>
#include <cstdio>
#include <optional>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/str_format.h"
#include "base/metrics.h"
#include "base/mutex.h"
#include "google/protobuf/util/time_util.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "legd/v1/perception_service.grpc.pb.h"
#include "proto/config_rules.h"
#include "server/rpc/grpc_server.h"
#include "server/rpc/live_publisher.h"
#include "server/rpc/perception_service.h"

ABSL_FLAG(double, seconds, 10, "Length of each run");
ABSL_FLAG(int, beams, 900,
          "Beams per scan (900: the simulation; 25200: the densest R2000 setting)");
ABSL_FLAG(double, publish_hz, 20, "Scan rate");
ABSL_FLAG(double, client_hz, 5, "How many frames per second the slow client can handle");

namespace legd {
namespace {

struct Setting {
  const char* name;
  bool bdp_probe;
  int lookahead_bytes;  // 0: gRPC's default
  double max_rate_hz;   // asked of the server
  // Read on a thread of its own into a latest-wins slot, and process from
  // the slot: the client-side half of latest-wins.
  bool drain_thread = false;
};

struct Result {
  int frames = 0;
  double median_ms = 0, p95_ms = 0, max_ms = 0;
};

Result Run(const std::string& address, const Setting& s, double seconds, double client_hz) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  args.SetMaxReceiveMessageSize(16 << 20);
  if (!s.bdp_probe) args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  if (s.lookahead_bytes > 0) args.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, s.lookahead_bytes);
  auto channel = grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
  auto stub = v1::Perception::NewStub(channel);
  grpc::ClientContext ctx;
  v1::StreamScansRequest req;
  req.set_max_rate_hz(s.max_rate_hz);
  auto reader = stub->StreamScans(&ctx, req);
  std::vector<double> ages_ms;
  const absl::Time end = absl::Now() + absl::Seconds(seconds);
  const absl::Duration work = absl::Seconds(1.0 / client_hz);
  // The first second fills the pipes; measure after it.
  const absl::Time measure_from = absl::Now() + absl::Seconds(1);
  const auto age_ms = [](const v1::Scan& scan) {
    const absl::Time published = absl::FromUnixNanos(
        google::protobuf::util::TimeUtil::TimestampToNanoseconds(scan.publish_time()));
    return absl::ToDoubleMilliseconds(absl::Now() - published);
  };
  if (s.drain_thread) {
    legd::Mutex mu;
    std::optional<v1::Scan> latest;
    bool ended = false;
    std::thread drain([&] {
      v1::Scan scan;
      while (reader->Read(&scan)) {
        legd::MutexLock l(&mu);
        latest = scan;
      }
      legd::MutexLock l(&mu);
      ended = true;
    });
    while (absl::Now() < end) {
      std::optional<v1::Scan> scan;
      {
        legd::MutexLock l(&mu);
        if (ended) break;
        scan.swap(latest);
      }
      if (scan && absl::Now() > measure_from) ages_ms.push_back(age_ms(*scan));
      absl::SleepFor(work);
    }
    ctx.TryCancel();
    drain.join();
  } else {
    v1::Scan scan;
    while (absl::Now() < end && reader->Read(&scan)) {
      if (absl::Now() > measure_from) ages_ms.push_back(age_ms(scan));
      absl::SleepFor(work);  // the client's own processing
    }
    ctx.TryCancel();
  }
  reader->Finish();
  Result r;
  r.frames = static_cast<int>(ages_ms.size());
  if (ages_ms.empty()) return r;
  std::sort(ages_ms.begin(), ages_ms.end());
  r.median_ms = ages_ms[ages_ms.size() / 2];
  r.p95_ms = ages_ms[std::min(ages_ms.size() - 1, ages_ms.size() * 95 / 100)];
  r.max_ms = ages_ms.back();
  return r;
}

int Main() {
  const double seconds = absl::GetFlag(FLAGS_seconds);
  const int beams = absl::GetFlag(FLAGS_beams);
  const double publish_hz = absl::GetFlag(FLAGS_publish_hz);
  const double client_hz = absl::GetFlag(FLAGS_client_hz);
  v1::DaemonConfig config;
  config.mutable_server()->set_grpc_address("127.0.0.1:0");
  MaterializeDefaults(&config);
  RealClock clock;
  auto metrics = metrics::CreateNullRegistry();
  rpc::AuthPolicy auth;
  rpc::StreamLimiter limiter(64);
  rpc::LivePublisher hub(config.robot(), config.following().lock(), &clock, metrics.get());
  rpc::PerceptionService service(&hub, rpc::CallEnv{&auth, &limiter, &clock});
  auto server = rpc::GrpcServer::Start(config.server(), {{"legd.v1.Perception", &service}});
  if (!server.ok()) {
    std::fprintf(stderr, "legd-stream-staleness: %s\n",
                 std::string(server.status().message()).c_str());
    return 1;
  }
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    LaserScan scan;
    scan.angle_min_rad = -M_PI;
    scan.angle_increment_rad = 2 * M_PI / beams;
    scan.range_max_m = 30;
    scan.ranges_m.assign(beams, 4.0f);
    scan.intensities.assign(beams, 1000.0f);
    pipeline::PipelineOutput out;
    for (uint64_t seq = 1; !stop; ++seq) {
      scan.acquisition_time = absl::Now();
      hub.OnScan(scan, seq, seq, std::nullopt, out, absl::Now());
      absl::SleepFor(absl::Seconds(1.0 / publish_hz));
    }
  });
  const Setting settings[] = {
      {"default channel", true, 0, 0},
      {"BDP probe off", false, 0, 0},
      {"BDP off, 64 KiB lookahead", false, 64 << 10, 0},
      {"BDP off, 16 KiB lookahead", false, 16 << 10, 0},
      {"default channel, max_rate_hz = client rate", true, 0, client_hz},
      {"default channel, reader thread keeps latest", true, 0, 0, true},
  };
  std::printf(
      "legd-stream-staleness: %d-beam scans at %.0f Hz, client handles %.1f frames/s, %.0f s per "
      "run\n",
      beams, publish_hz, client_hz, seconds);
  std::printf("%-44s %7s %10s %10s %10s\n", "client setting", "frames", "median ms", "p95 ms",
              "max ms");
  for (const Setting& s : settings) {
    const Result r = Run((*server)->listen_address(), s, seconds, client_hz);
    std::printf("%-44s %7d %10.1f %10.1f %10.1f\n", s.name, r.frames, r.median_ms, r.p95_ms,
                r.max_ms);
  }
  stop = true;
  publisher.join();
  hub.CloseAll(absl::UnavailableError("done"));
  (*server)->Shutdown(absl::Seconds(1));
  return 0;
}

}  // namespace
}  // namespace legd

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  return legd::Main();
}
