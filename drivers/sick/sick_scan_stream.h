#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "absl/time/time.h"
#include "absl/types/span.h"
#include "base/laser_scan.h"
#include "drivers/sick/cola_framing.h"
#include "drivers/sick/cola_telegram.h"
#include "drivers/sick/device_clock.h"
#include "drivers/sick/lmd_scandata.h"

namespace legd::sick {

// One session's bytes to scans and answers: framing in the session's
// dialect, every LMDscandata telegram decoded, checked and converted, the
// device's clock mapped onto the host's, and every other telegram handed
// on (answers interleave with scans, device-protocols.md §D11.4). Pure:
// the caller reads the socket and says when each read returned.
class SickScanStream {
 public:
  // Monotonic over the session; the driver adds them to earlier sessions'.
  struct Counters {
    uint64_t telegrams = 0;          // framed
    uint64_t invalid_telegrams = 0;  // framed but not decodable
    uint64_t scans = 0;              // published
    uint64_t error_scans = 0;        // dropped: the device reported an error
    uint64_t warning_scans = 0;      // published with a device warning
    uint64_t lost_scans = 0;         // gaps in the telegram counter
    uint64_t resyncs = 0;            // framer searches after garbage or a bad telegram
    uint64_t bad_checksums = 0;      // CoLa-B

    Counters operator+(const Counters& o) const;
  };
  using OnScan = std::function<void(LaserScan scan)>;
  using OnTelegram = std::function<void(const Telegram& telegram)>;

  SickScanStream(Dialect dialect, ScanConversion conversion)
      : framer_(dialect), conversion_(conversion) {}

  // The bytes one read returned at `wall` (the host's steady time as a
  // wall time). Scans get acquisition_time from the device's time since
  // start-up mapped onto `wall`'s clock, taken as the scan's first point.
  // Unconfirmed (✘): SICK's sick_scan_xd comments the field as "the time
  // at the zero index before the measurement itself starts"
  // (sick_lmd_scandata_parser.cpp), SICK's TiM5xx document as the end of
  // the scan (§D6); the captures fit "start" on the LMS.

  void Add(absl::Span<const uint8_t> bytes, absl::Time wall, const OnScan& on_scan,
           const OnTelegram& on_other);

  Counters counters() const;
  // The device status of the latest dropped or warned scan ("01 00"), and
  // what was wrong with the latest undecodable telegram (empty: none).
  const std::string& last_status() const { return last_status_; }
  const std::string& last_invalid() const { return last_invalid_; }
  const std::string& framing_error() const { return framer_.last_error(); }

 private:
  void Scan(const std::string& payload, absl::Time wall, const OnScan& on_scan);

  ColaFramer framer_;
  const ScanConversion conversion_;
  DeviceClock clock_;
  Counters c_;
  bool have_counter_ = false;
  uint16_t last_telegram_counter_ = 0;
  std::string last_status_, last_invalid_;
  std::string payload_;
};

}  // namespace legd::sick
