#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"
#include "drivers/net/socket.h"
#include "drivers/r2000/emulator/scan_scene.h"
#include "drivers/sick/cola_framing.h"
#include "drivers/sick/emulator/sick_model.h"
#include "drivers/sick/lmd_scandata.h"

namespace legd::sick {

// Faults the emulated device can inject (comparable to the R2000
// emulator's).
struct SickEmulatorFaults {
  bool stall = false;                   // connections stay open; nothing is answered or sent
  bool split_writes = false;            // every telegram written in random 1..300-byte pieces
  double garbage_probability = 0;       // 1..40 junk bytes (never 02/03) before a telegram
  double bad_checksum_probability = 0;  // CoLa-B scans sent with a wrong checksum
  double drop_probability = 0;          // scans not sent (the counters still advance)
  bool device_error = false;            // device status 00 01 in every scan, SCdevicestate 2
  bool refuse_login = false;            // SetAccessMode answers 0
  // Added to the device's µs counters (wrapping as they do): the device's
  // clock this far from "µs since power-on".
  int64_t timestamp_offset_us = 0;
};

// Parses "stall,split_writes,garbage=P,bad_checksum=P,drop=P,device_error,
// refuse_login,timestamp_offset_us=N" (any subset; "" or "none" for none).
absl::StatusOr<SickEmulatorFaults> ParseSickEmulatorFaults(const std::string& text);

// An emulated SICK TiM/LMS on one TCP port in one dialect: answers the
// session's SOPAS commands (SetAccessMode, DeviceIdent, SerialNumber,
// FirmwareVersion, SCdevicestate, LMPscancfg, LMCstartmeas/LMCstopmeas,
// Run, sWN, sEN LMDscandata, sRN LMDscandata), unknown names with sFA
// (codes ✘: 3 variable, 2 method, F event, C command type), and streams
// LMDscandata rendered from a scene to every connection that registered
// for it. Used in-process by tests and as `sick-emulator`.
class SickEmulator {
 public:
  struct Options {
    std::string host = "127.0.0.1";
    uint16_t port = 0;  // 0: any free port
    Dialect dialect = Dialect::kColaB;
    SickModel model = Tim571Model();
    SickEmulatorFaults faults;
    std::shared_ptr<r2000::ScanSceneInterface> scene;  // null: r2000::StaticScene
    uint32_t seed = 1;
    // sWN and LMCstartmeas/LMCstopmeas need a login first (sFA A / sFA 1).
    bool require_login = false;
    // The device's time: its up time, its scan counter's clock and reboots
    // (monotonic reading). Must outlive the emulator; nullptr: the host's.
    // Scans are paced on the host's steady clock whatever this is.
    const Clock* clock = nullptr;
  };
  struct Stats {
    uint64_t scans = 0;           // measured
    uint64_t scan_telegrams = 0;  // sent
    uint64_t dropped_scans = 0;   // by the drop fault
    uint64_t bad_checksums = 0;   // sent
    uint64_t garbage_bytes = 0;   // sent
    uint64_t requests = 0;
    uint64_t errors = 0;       // sFA answers
    uint64_t connections = 0;  // accepted
    int open_connections = 0;
    int streaming_connections = 0;
  };

  static absl::StatusOr<std::unique_ptr<SickEmulator>> Start(Options options);
  ~SickEmulator();
  SickEmulator(const SickEmulator&) = delete;
  SickEmulator& operator=(const SickEmulator&) = delete;

  uint16_t port() const { return port_; }
  Stats stats() const;
  void SetFaults(const SickEmulatorFaults& faults);
  // A power cycle: every connection closes, connections made within `down`
  // are closed at once, and the device's clock and counters start again.
  void Reboot(absl::Duration down);

  // The scan the device would send now to a connection whose telegram
  // counter is `telegram_counter` (exposed so tests can check the encoder
  // without sockets).
  LmdScanData RenderScan(uint16_t telegram_counter, uint32_t now_us) ABSL_LOCKS_EXCLUDED(mu_);

 private:
  LmdScanData RenderScanLocked(uint16_t telegram_counter, uint32_t now_us)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  struct Client {
    net::UniqueFd fd;
    std::unique_ptr<ColaFramer> framer;
    std::string pending;  // bytes not yet taken by the socket
    bool logged_in = false;
    bool streaming = false;
    uint16_t telegram_counter = 0;
  };

  explicit SickEmulator(Options options, net::UniqueFd listen, uint16_t port);
  void Loop();
  void AcceptAll() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Reads what a client sent and answers it; false when it went away.
  bool Serve(Client* c) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  std::string Answer(Client* c, const std::string& request) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  std::string Error(uint16_t code) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void ServeScan() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Queues one framed telegram, with the garbage fault, and writes.
  void Send(Client* c, std::string framed) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void Flush(Client* c) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  static uint32_t ScanMicros(const SickModel& m);
  uint32_t DeviceMicros() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  bool Chance(double p) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const Options options_;
  const net::UniqueFd listen_;
  const uint16_t port_;
  std::shared_ptr<r2000::ScanSceneInterface> scene_;

  mutable legd::Mutex mu_;
  SickEmulatorFaults faults_ ABSL_GUARDED_BY(mu_);
  std::vector<std::unique_ptr<Client>> clients_ ABSL_GUARDED_BY(mu_);
  const Clock* const clock_;
  MonoTime boot_time_ ABSL_GUARDED_BY(mu_);
  MonoTime down_until_ ABSL_GUARDED_BY(mu_) = MonoTime::FromEpoch(-absl::InfiniteDuration());
  bool measuring_ ABSL_GUARDED_BY(mu_) = true;  // a TiM measures from power-on (§D5)
  uint16_t scan_counter_ ABSL_GUARDED_BY(mu_) = 0;
  Stats stats_ ABSL_GUARDED_BY(mu_);
  std::mt19937 rng_ ABSL_GUARDED_BY(mu_);
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace legd::sick
