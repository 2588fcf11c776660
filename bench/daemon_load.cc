// legd-load: the daemon end to end under subscriber load. Starts the real
// legd on the R2000 emulator (in this process, over loopback) rendering a
// simulated scenario, opens N subscribers on every stream (scans, leg
// clusters, tracks, target lock, velocity setpoints) plus the live view, and
// prints for each N:
//  - scan complete -> subscriber: from the moment the emulator sent the
//    scan's last packet to a frame computed from it arriving at a
//    subscriber, p50 / p99 / max over the first frame from each scan of
//    every stream (frames name their scan by scan_sequence; the Scan stream
//    pairs it with the sensor's scan number, which the emulator reports as
//    it sends); later frames from a scan (the motion loop's own zeros) are
//    counted by their limit reason;
//  - the daemon's own legd_end_to_end_latency_seconds (last beam -> frames
//    handed to the streams), p50 / p99 from its histogram over the window;
//  - the daemon's CPU use (per cent of one core, /proc/PID/stat over the
//    window) and resident memory at the end;
//  - drops: frames a subscriber missed (gaps in each stream's sequence);
//  - the CPU this process used (the subscribers and the emulator share the
//    machine with the daemon).
//
//   legd-load [--subscribers=1,8,32,128] [--seconds=10] [--settle_seconds=3]
//             [--scan_frequency_hz=50] [--samples_per_scan=3600] [--transport=tcp|udp]
//             [--scenario=crossing]

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "base/mutex.h"
#include "bench/daemon_probe.h"
#include "client/legd_client.h"
#include "drivers/r2000/emulator/r2000_emulator.h"
#include "sim/scenario_loader.h"
#include "sim/sim_scene.h"
#include "tests/testing/daemon_process.h"
#include "tests/testing/metrics_text.h"
#include "tests/testing/subprocess.h"

ABSL_FLAG(std::vector<std::string>, subscribers, std::vector<std::string>({"1", "8", "32", "128"}),
          "Subscribers per stream, one run each");
ABSL_FLAG(double, seconds, 10, "Measuring window of each run");
ABSL_FLAG(double, settle_seconds, 3, "Streaming before the window opens");
ABSL_FLAG(int, scan_frequency_hz, 50, "The emulated R2000's scan rate");
ABSL_FLAG(int, samples_per_scan, 3600, "The emulated R2000's beams per scan");
ABSL_FLAG(std::string, transport, "tcp", "The R2000's scan data transport: tcp or udp");
ABSL_FLAG(std::string, scenario, "crossing", "The simulated world (a built-in name or a file)");

namespace legd {
namespace {

// What every subscriber records while the window is open.
constexpr int kStreams = 5;
// Each stream is opened once for the whole run (it ends at the first frame
// after the run stops).
constexpr absl::Duration kStreamFor = absl::Minutes(10);
constexpr const char* kStreamNames[kStreams] = {"scans", "clusters", "tracks", "lock", "setpoints"};

struct Arrival {
  int stream;
  uint64_t scan_sequence;
  absl::Time when;
};
struct Tally {
  std::vector<Arrival> arrivals;
  uint64_t frames = 0, dropped = 0;
  // Frames from a scan a stream had already sent one from (the motion loop's
  // own zeros: stale, e-stop, fault), by the setpoint's limit reason.
  std::map<std::string, uint64_t> again;
};

class Recorder {
 public:
  bool measuring() const { return measuring_.load(); }
  void SetMeasuring(bool on) { measuring_.store(on); }

  // From the emulator: scan `number` left the sensor at `sent`.
  void ScanSent(uint16_t number, absl::Time sent) {
    MutexLock l(&mu_);
    sent_[number] = sent;
  }
  // From a Scan frame: the daemon's scan_sequence is the sensor's scan `number`.
  void ScanNumbered(uint64_t scan_sequence, uint64_t number) {
    MutexLock l(&mu_);
    number_of_[scan_sequence] = static_cast<uint16_t>(number);
  }
  void Merge(Tally t) {
    MutexLock l(&mu_);
    all_.arrivals.insert(all_.arrivals.end(), t.arrivals.begin(), t.arrivals.end());
    all_.frames += t.frames;
    all_.dropped += t.dropped;
    for (const auto& [reason, n] : t.again) all_.again[reason] += n;
  }
  std::string Again() {
    MutexLock l(&mu_);
    std::string out;
    for (const auto& [reason, n] : all_.again)
      absl::StrAppend(&out, out.empty() ? "" : ", ", reason, " ", n);
    return out.empty() ? "none" : out;
  }
  // Once every subscriber has merged: scan sent -> frame arrived, ms, for
  // every frame whose scan is known (of stream `stream`, or of all when
  // negative); and how many were not.
  std::vector<double> LatenciesMs(int stream, size_t* unknown) {
    MutexLock l(&mu_);
    std::vector<double> out;
    *unknown = 0;
    for (const Arrival& a : all_.arrivals) {
      if (stream >= 0 && a.stream != stream) continue;
      const auto n = number_of_.find(a.scan_sequence);
      const auto sent = n == number_of_.end() ? sent_.end() : sent_.find(n->second);
      if (sent == sent_.end()) {
        ++*unknown;
        continue;
      }
      out.push_back(absl::ToDoubleMilliseconds(a.when - sent->second));
    }
    return out;
  }
  uint64_t frames() {
    MutexLock l(&mu_);
    return all_.frames;
  }
  uint64_t dropped() {
    MutexLock l(&mu_);
    return all_.dropped;
  }

 private:
  std::atomic<bool> measuring_{false};
  Mutex mu_;
  std::map<uint16_t, absl::Time> sent_ ABSL_GUARDED_BY(mu_);
  std::map<uint64_t, uint16_t> number_of_ ABSL_GUARDED_BY(mu_);
  Tally all_ ABSL_GUARDED_BY(mu_);
};

// One subscriber of one stream on its own channel, until `stop`.
template <typename Msg, typename WatchFn>
std::thread Subscribe(int stream, const std::string& address, Recorder* rec,
                      const std::atomic<bool>* stop, WatchFn watch) {
  return std::thread([stream, address, rec, stop, watch] {
    client::LegdClient c(address, absl::Seconds(5));
    Tally t;
    while (!*stop) {
      uint64_t last = 0;  // a new stream: the frames between two are not this one's drops
      uint64_t last_scan = 0;
      const absl::Time opened = absl::Now();
      const absl::Status s = watch(&c, [&](const Msg& m) {
        const absl::Time now = absl::Now();
        if constexpr (std::is_same_v<Msg, v1::Scan>)
          rec->ScanNumbered(m.scan_sequence(), m.scan_number());
        if (rec->measuring()) {
          // The first frame from a scan is its latency; the motion loop's
          // own zeros (stale data, e-stop, a fault) carry the last scan's
          // sequence and are counted apart, not as that scan arriving late.
          if (m.scan_sequence() != last_scan) {
            t.arrivals.push_back({stream, m.scan_sequence(), now});
          } else if constexpr (std::is_same_v<Msg, v1::VelocitySetpoint>) {
            ++t.again[v1::LimitReason_Name(m.limit_reason())];
          } else {
            ++t.again[kStreamNames[stream]];
          }
          ++t.frames;
          if (last != 0 && m.sequence() > last + 1) t.dropped += m.sequence() - last - 1;
        }
        last = m.sequence();
        last_scan = m.scan_sequence();
        return !*stop;
      });
      // A stream refused or broken at once (the daemon gone, a limit): do
      // not spin.
      if (!s.ok() && absl::Now() - opened < absl::Milliseconds(100))
        absl::SleepFor(absl::Milliseconds(100));
    }
    rec->Merge(std::move(t));
  });
}

int RunOnce(int subscribers) {
  const std::string dir = testing::MakeTempDir();
  auto scenario = sim::LoadScenario(absl::GetFlag(FLAGS_scenario));
  if (!scenario.ok())
    return std::fprintf(stderr, "%s\n", std::string(scenario.status().message()).c_str()), 1;
  Recorder rec;
  r2000::R2000Emulator::Options lo;
  lo.scene = std::make_shared<sim::SimScene>(*scenario, 1);
  lo.on_scan_sent = [&rec](uint16_t number, absl::Time sent) { rec.ScanSent(number, sent); };
  auto lidar = r2000::R2000Emulator::Start(lo);
  if (!lidar.ok())
    return std::fprintf(stderr, "emulator: %s\n", std::string(lidar.status().message()).c_str()), 1;
  const std::string cfg = dir + "/legd.textproto";
  std::ofstream(cfg)
      << "following { enabled_on_start: true lock { lock_on_start: LOCK_ON_START_NEAREST } }\n"
         "server { max_streams_per_connection: 1024 web_address: \"127.0.0.1:0\" foxglove_address: "
         "\"127.0.0.1:0\" }\n";
  const std::string uri =
      absl::StrCat("r2000://127.0.0.1:", (*lidar)->http_port(),
                   "?scan_frequency_hz=", absl::GetFlag(FLAGS_scan_frequency_hz),
                   "&samples_per_scan=", absl::GetFlag(FLAGS_samples_per_scan),
                   "&transport=", absl::GetFlag(FLAGS_transport));
  auto daemon =
      testing::DaemonProcess::Start(dir, {"--config=" + cfg, "--lidar=" + uri, "--motors=none"});
  if (!daemon.ok())
    return std::fprintf(stderr, "legd: %s\n", std::string(daemon.status().message()).c_str()), 1;
  const std::string address = (*daemon)->grpc_address();
  std::atomic<bool> stop{false};
  std::vector<std::thread> clients;
  for (int i = 0; i < subscribers; ++i) {
    clients.push_back(Subscribe<v1::Scan>(
        0, address, &rec, &stop,
        [](client::LegdClient* c, auto on) { return c->WatchScans({}, on, kStreamFor); }));
    clients.push_back(Subscribe<v1::LegClusterFrame>(
        1, address, &rec, &stop,
        [](client::LegdClient* c, auto on) { return c->WatchLegClusters({}, on, kStreamFor); }));
    clients.push_back(Subscribe<v1::TrackFrame>(
        2, address, &rec, &stop,
        [](client::LegdClient* c, auto on) { return c->WatchTracks({}, on, kStreamFor); }));
    clients.push_back(Subscribe<v1::TargetLock>(
        3, address, &rec, &stop,
        [](client::LegdClient* c, auto on) { return c->WatchTargetLock({}, on, kStreamFor); }));
    clients.push_back(Subscribe<v1::VelocitySetpoint>(
        4, address, &rec, &stop, [](client::LegdClient* c, auto on) {
          return c->WatchVelocitySetpoints({}, on, kStreamFor);
        }));
  }
  client::LegdClient control(address, absl::Seconds(5));
  std::atomic<uint64_t> view_frames{0};
  clients.push_back(bench::OpenLiveView(bench::WebAddress(&control), &stop, &view_frames));
  absl::SleepFor(absl::Seconds(absl::GetFlag(FLAGS_settle_seconds)));

  const int pid = (*daemon)->process().pid();
  auto before = testing::ScrapeMetrics((*daemon)->metrics_address());
  const double cpu0 = bench::ProcessCpuSeconds(pid), own0 = bench::ProcessCpuSeconds(getpid());
  const absl::Time t0 = absl::Now();
  const uint64_t view0 = view_frames.load();
  rec.SetMeasuring(true);
  absl::SleepFor(absl::Seconds(absl::GetFlag(FLAGS_seconds)));
  rec.SetMeasuring(false);
  const double cpu1 = bench::ProcessCpuSeconds(pid), own1 = bench::ProcessCpuSeconds(getpid());
  const double wall = absl::ToDoubleSeconds(absl::Now() - t0);
  const uint64_t view1 = view_frames.load();
  const double rss = bench::ProcessResidentBytes(pid);
  auto after = testing::ScrapeMetrics((*daemon)->metrics_address());
  bench::EndRun(&stop, &clients, daemon->get(), dir);
  if (!before.ok() || !after.ok() || cpu0 < 0 || cpu1 < 0)
    return std::fprintf(stderr, "daemon figures unreadable\n"), 1;
  size_t unknown = 0;
  const std::vector<double> latency = rec.LatenciesMs(-1, &unknown);
  std::string by_stream;
  for (int k = 0; k < kStreams; ++k) {
    size_t u;
    const auto l = rec.LatenciesMs(k, &u);
    absl::StrAppend(
        &by_stream, " ", kStreamNames[k], " ",
        absl::StrFormat("%.2f/%.2f", bench::Quantile(l, 0.5), bench::Quantile(l, 0.99)));
  }
  const std::string e2e = "legd_end_to_end_latency_seconds";
  std::printf(
      "%4d subscribers/stream: %7llu frames, %llu dropped | scan sent -> subscriber p50 %.2f ms "
      "p99 %.2f ms max %.2f ms "
      "(%zu frames not timed) | daemon end-to-end p50 %.2f ms p99 %.2f ms | CPU %.1f %% of a core, "
      "RSS %.0f MB "
      "| live view %.0f frames/s | this process (subscribers and emulator) %.0f %% of a core\n"
      "      p50/p99 ms by stream:%s | again from a scan already sent: %s\n",
      subscribers, static_cast<unsigned long long>(rec.frames()),
      static_cast<unsigned long long>(rec.dropped()), bench::Quantile(latency, 0.5),
      bench::Quantile(latency, 0.99), bench::Quantile(latency, 1.0), unknown,
      1000 * bench::HistogramQuantile(*before, *after, e2e, 0.5),
      1000 * bench::HistogramQuantile(*before, *after, e2e, 0.99), 100 * (cpu1 - cpu0) / wall,
      rss / (1 << 20), static_cast<double>(view1 - view0) / wall, 100 * (own1 - own0) / wall,
      by_stream.c_str(), rec.Again().c_str());
  std::fflush(stdout);
  // With subscribers, no timed frame means the run measured nothing; with none
  // (the daemon and the live view alone) there is nothing to time.
  return latency.empty() && subscribers > 0 ? 1 : 0;
}

}  // namespace
}  // namespace legd

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  return legd::bench::RunForEachCount(absl::GetFlag(FLAGS_subscribers), legd::RunOnce);
}
