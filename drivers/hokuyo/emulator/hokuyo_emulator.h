#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"
#include "drivers/hokuyo/scan_command.h"
#include "drivers/hokuyo/scip_reply.h"
#include "drivers/net/socket.h"
#include "drivers/r2000/emulator/scan_scene.h"

namespace legd::hokuyo {

// Faults the emulator can inject (device-protocols.md §C10's list and the
// R2000 emulator's).
struct HokuyoFaults {
  bool split_writes = false;            // every reply in random 1..40-byte writes
  double garbage_probability = 0;       // junk before a reply: binary bytes, or a "junk\n\n" block
  double bad_checksum_probability = 0;  // one data line's sum of a scan reply corrupted
  double error_status_probability = 0;  // a scan reply carries `error_status` instead of 99
  std::string error_status = "50";      // 50..97: hardware trouble (§C2 ◐)
  bool stall = false;                   // connection open, nothing sent
  // The sensor's clock this far ahead (mod 2^24): near 16777215 it wraps
  // within seconds (§C6).
  uint32_t timestamp_offset_ms = 0;
};

// Sensor models and their PP values (§C9).
enum class HokuyoModel { kUst10lx, kUtm30lxEw };
SensorParameters ModelParameters(HokuyoModel model);

// An emulated Hokuyo on a TCP port: one client at a time (a newer one
// replaces it), the SCIP commands a driver uses (QT, RS, RT, VV, PP, II,
// BM, TM0/1/2, MD, ME), MD/ME streaming at the model's scan period with
// scans rendered from an r2000::ScanSceneInterface, and fault injection.
// Choices no source confirms (✘, §C10): streaming goes on when a client
// disconnects (so the next one must QT), unknown commands get 0E, and so
// does everything but QT/TM/VV/II in time-adjust mode.
class HokuyoEmulator {
 public:
  struct Options {
    std::string host = "127.0.0.1";
    uint16_t port = 0;  // 0: any free port (the device uses 10940)
    HokuyoModel model = HokuyoModel::kUst10lx;
    HokuyoFaults faults;
    std::shared_ptr<r2000::ScanSceneInterface> scene;  // null: StaticScene
    uint32_t seed = 1;
  };
  struct Stats {
    uint64_t connections = 0;
    uint64_t refused_connections = 0;  // while rebooting
    uint64_t commands = 0;
    uint64_t scans_sent = 0;
    uint64_t garbage = 0;
    uint64_t bad_checksums = 0;
    uint64_t error_statuses = 0;
    uint64_t resets = 0;  // RS, RT and reboots: the clock zeroed
  };

  static absl::StatusOr<std::unique_ptr<HokuyoEmulator>> Start(Options options);
  ~HokuyoEmulator();
  HokuyoEmulator(const HokuyoEmulator&) = delete;
  HokuyoEmulator& operator=(const HokuyoEmulator&) = delete;

  uint16_t port() const { return port_; }
  Stats stats() const;
  bool streaming() const;
  void SetFaults(const HokuyoFaults& faults);
  // Power cycle: the connection drops, connections are closed at once for
  // `down`, streaming stops and the clock restarts from 0.
  void Reboot(absl::Duration down);
  // The connection closes, as a switch or a cable fault would.
  void CloseConnection();

  // The reply block to one command line (without its line feed), as the
  // socket gets it; streaming starts or stops as the command says.
  std::string HandleCommand(const std::string& line);

 private:
  struct Stream {
    ScanCommand command;
    std::string tag;
    int remaining = 0;  // for a finite MD; 0 with command.scans == 0: endless
    MonoTime next;
  };

  explicit HokuyoEmulator(Options options);
  void Loop();
  void Accept() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void ReadCommands() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void ServeScan(MonoTime now) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void Queue(const std::string& block) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void Flush() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  std::string Handle(const std::string& line) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  std::string StartScans(const std::string& line) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  std::string Reply(const std::string& echo, const std::string& status,
                    std::vector<std::string> lines = {}) const;
  uint32_t SensorMs() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void ResetClock() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const Options options_;
  const SensorParameters params_;
  const RealClock clock_;
  const MonoTime boot_;
  std::shared_ptr<r2000::ScanSceneInterface> scene_;
  net::UniqueFd listen_fd_;
  uint16_t port_ = 0;

  mutable legd::Mutex mu_;
  HokuyoFaults faults_ ABSL_GUARDED_BY(mu_);
  net::UniqueFd client_ ABSL_GUARDED_BY(mu_);
  std::string in_ ABSL_GUARDED_BY(mu_);   // command bytes not yet a line
  std::string out_ ABSL_GUARDED_BY(mu_);  // reply bytes not yet accepted by the socket
  std::unique_ptr<Stream> stream_ ABSL_GUARDED_BY(mu_);
  bool laser_on_ ABSL_GUARDED_BY(mu_) = false;
  bool time_adjust_ ABSL_GUARDED_BY(mu_) = false;
  MonoTime clock_zero_ ABSL_GUARDED_BY(mu_);
  MonoTime down_until_ ABSL_GUARDED_BY(mu_);
  uint16_t scan_number_ ABSL_GUARDED_BY(mu_) = 0;
  Stats stats_ ABSL_GUARDED_BY(mu_);
  std::mt19937 rng_ ABSL_GUARDED_BY(mu_);
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace legd::hokuyo
