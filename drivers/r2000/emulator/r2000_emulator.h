#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"
#include "drivers/net/socket.h"
#include "drivers/r2000/emulator/packet_generator.h"
#include "drivers/r2000/emulator/parameter_store.h"
#include "drivers/r2000/emulator/scan_scene.h"
#include "nlohmann/json.hpp"

struct mg_context;
struct mg_connection;

namespace legd::r2000 {

// Faults the emulator can inject into its output (device-protocols.md §A12).
struct EmulatorFaults {
  bool split_writes = false;       // TCP: each packet written in random pieces
  double garbage_probability = 0;  // TCP: random bytes before a packet
  double udp_drop_probability = 0;
  double udp_reorder_probability = 0;  // UDP: a datagram held back behind the next
  bool v100_header = false;            // the 60-byte protocol 1.00 header
  bool stall = false;                  // keep connections open, send nothing
  bool ignore_watchdog_feeds = false;  // accept feed_watchdog but let the watchdog expire
  // The cable pulled: nothing reaches the host (no scan data, HTTP requests
  // closed unanswered) and nothing reaches the device (watchdog feeds lost,
  // so its handles expire), yet no connection is reset by the device.
  bool unreachable = false;
  // Headers that lie, and a sensor in trouble: the packets still flow, but
  // legd must not take them as usable data (docs/reliability.md).
  uint32_t header_frequency_mhz = 0;  // non-zero: every header claims this scan frequency
  int header_points_delta = 0;        // added to every header's num_points_scan
  uint32_t status_flags = 0;          // OR-ed into every packet's status_flags
  // The sensor's clock this far ahead of the host's (negative: behind);
  // the data stays usable.
  double timestamp_offset_s = 0;
  // Whether the faults above leave the packets usable for legd.
  bool CorruptsData() const {
    return header_frequency_mhz != 0 || header_points_delta != 0 || status_flags != 0;
  }
};

// An emulated R2000: the PFSDP HTTP command interface (GET only, one reply
// per connection), the parameter store, up to three scan-output handles over
// TCP or UDP with per-handle watchdogs, scans rendered from a scene, and
// fault injection. Used in-process by tests and as `r2000-emulator`.
class R2000Emulator {
 public:
  struct Options {
    std::string host = "127.0.0.1";  // HTTP, TCP data and UDP sending sockets bind here
    uint16_t http_port = 0;          // 0: any free port
    EmulatorFaults faults;
    std::shared_ptr<ScanSceneInterface> scene;  // null: StaticScene
    uint32_t seed = 1;
    absl::Duration reboot_time = absl::Seconds(2);  // reboot_device takes this long
    // Called with each scan's number once its last packet is sent (on the
    // emulator's thread, under its lock: keep it short). For load tools
    // that time a scan from the moment the sensor finished sending it.
    std::function<void(uint16_t scan_number, absl::Time sent)> on_scan_sent;
    // The device's time: its up time, its clock, reboots and watchdogs
    // (monotonic reading; `sent` above is the wall reading). Must outlive
    // the emulator; nullptr: the host's. Scans are paced on the host's
    // steady clock whatever this is: they go out over real sockets.
    const Clock* clock = nullptr;
  };
  struct Reply {
    int http_status = 200;
    nlohmann::json body;
  };
  struct Stats {
    uint64_t scans = 0;
    uint64_t packets_sent = 0;
    // Of those, the ones sent while no fault made them unusable (a header
    // lie, an error flag): what legd may move on. Counted once the host's
    // socket has taken all of them (over TCP, bytes a full socket would not
    // take wait for the next scan), so never before the host could read them.
    uint64_t usable_packets_sent = 0;
    uint64_t packets_dropped = 0;  // by fault injection or a full socket
    uint64_t handles_opened = 0;
    uint64_t watchdog_expiries = 0;
    uint64_t http_requests = 0;
  };

  static absl::StatusOr<std::unique_ptr<R2000Emulator>> Start(Options options);
  ~R2000Emulator();
  R2000Emulator(const R2000Emulator&) = delete;
  R2000Emulator& operator=(const R2000Emulator&) = delete;

  uint16_t http_port() const { return http_port_; }
  int open_handles() const;
  Stats stats() const;
  // Where the UDP handles send their datagrams.
  std::vector<sockaddr_in> udp_targets() const;
  void SetFaults(const EmulatorFaults& faults);
  // Drops every handle and connection and ignores HTTP for `down`, as a
  // power cycle does.
  void Reboot(absl::Duration down);

  // One command with its percent-decoded arguments, as the HTTP handler
  // runs it (exposed so tests can drive the device without sockets).
  Reply HandleCommand(const std::string& command,
                      const std::vector<std::pair<std::string, std::string>>& args);

 private:
  struct Handle {
    std::string id;
    bool tcp = true;
    bool running = false;
    bool watchdog = true;
    int64_t watchdog_timeout_ms = 60000;
    int32_t start_angle = -1800000;
    int max_num_points_scan = 0;
    int skip_scans = 0;
    PacketType packet_type = PacketType::kA;
    MonoTime last_feed;
    net::UniqueFd listen_fd, client_fd;  // TCP
    net::UniqueFd udp_fd;                // UDP
    sockaddr_in udp_target{};
    std::string udp_address;
    uint16_t udp_port = 0;
    std::string pending;          // TCP bytes not yet accepted by the socket
    uint64_t pending_usable = 0;  // usable packets in `pending`: counted once it has gone
    std::string held_datagram;    // UDP reorder
  };

  explicit R2000Emulator(Options options);
  static int OnHttp(mg_connection* conn, void* self);
  void ScanLoop();
  void ServeScan() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Applies the header faults to a packet about to go out.
  void Lie(ScanPacket* p) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // One packet sent; if no fault spoils it, one more in `usable` (the
  // usable count, or a TCP handle's count waiting for its socket to take them).
  void CountSent(uint64_t* usable) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void SendTcp(Handle* h, const std::string& bytes) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void SendUdp(Handle* h, const std::string& bytes) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void ExpireWatchdogs(MonoTime now) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  Reply RequestHandle(bool tcp, const std::map<std::string, std::string>& args)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  Reply ConfigureHandle(Handle* h, const std::map<std::string, std::string>& args)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  Handle* FindHandle(const std::map<std::string, std::string>& args, Reply* error)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  uint64_t NtpNow() const;

  const Options options_;
  const Clock* const clock_;
  const MonoTime boot_time_;
  std::shared_ptr<ScanSceneInterface> scene_;
  mg_context* http_ = nullptr;
  uint16_t http_port_ = 0;

  mutable legd::Mutex mu_;
  ParameterStore params_ ABSL_GUARDED_BY(mu_);
  EmulatorFaults faults_ ABSL_GUARDED_BY(mu_);
  std::map<std::string, std::unique_ptr<Handle>> handles_ ABSL_GUARDED_BY(mu_);
  uint64_t next_handle_ ABSL_GUARDED_BY(mu_) = 1;
  uint16_t scan_number_ ABSL_GUARDED_BY(mu_) = 0;
  int settings_changed_scans_ ABSL_GUARDED_BY(mu_) = 0;
  MonoTime down_until_ ABSL_GUARDED_BY(mu_) = MonoTime::FromEpoch(-absl::InfiniteDuration());
  Stats stats_ ABSL_GUARDED_BY(mu_);
  std::mt19937 rng_ ABSL_GUARDED_BY(mu_);
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread scan_thread_;
};

}  // namespace legd::r2000
