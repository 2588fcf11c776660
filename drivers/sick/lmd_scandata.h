#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "base/laser_scan.h"
#include "drivers/sick/cola_framing.h"

namespace legd::sick {

// One channel of an LMDscandata telegram: DIST1..5 (distance, mm before
// scaling), RSSI1..5 (remission), in the 16-bit or the 8-bit block.
struct LmdChannel {
  std::string content;        // "DIST1", "RSSI1", ...
  float scale_factor = 1.0f;  // value = raw * scale_factor + scale_offset
  float scale_offset = 0.0f;
  int32_t start_angle = 0;     // 1/10000 degree, SICK frame (90° = straight ahead)
  uint16_t angular_step = 0;   // 1/10000 degree
  std::vector<uint16_t> data;  // 8-bit channels widened
};

struct LmdEncoder {
  uint32_t position = 0;  // ticks
  // mm/s. u16 in device-protocols.md §D6; sick_scan_xd reads it as int16
  // (◐): kept raw here, nothing uses it.
  uint16_t speed = 0;
};

// The decoded `sSN LMDscandata` (or polled `sRA LMDscandata`) telegram, in
// the field order of device-protocols.md §D6 (SICK's TiM table, four
// drivers and the real captures agree).
struct LmdScanData {
  bool polled = false;  // sRA rather than sSN
  uint16_t version = 0;
  uint16_t device_number = 0;
  uint32_t serial_number = 0;
  // Two bytes. The second is the status proper: 0 OK, 1 error; LMS also 2
  // contamination warning, 5 contamination error (◐). The real LMS511
  // telegram has 01 00 on a working device, so the first byte is not an
  // error flag (its meaning is unconfirmed ✘).
  uint8_t device_status[2] = {0, 0};
  uint16_t telegram_counter = 0;
  uint16_t scan_counter = 0;
  uint32_t time_since_startup_us = 0;  // device clock, wraps every 71.6 min
  uint32_t time_of_transmission_us = 0;
  uint8_t input_status[2] = {0, 0};
  uint8_t output_status[2] = {0, 0};   // byte order of the two unconfirmed ✘
  uint16_t reserved = 0;               // layer angle on MRS; 0 on TiM/LMS
  uint32_t scan_frequency = 0;         // 1/100 Hz
  uint32_t measurement_frequency = 0;  // 100 Hz (see MeasurementFrequencyHz)
  std::vector<LmdEncoder> encoders;
  std::vector<LmdChannel> channels16;
  std::vector<LmdChannel> channels8;
  // The optional tail; each block is a u16 flag and, if set, its contents.
  std::optional<std::vector<float>> position;  // 6 floats (x, y, z, rotations) + a u8 type
  uint8_t position_type = 0;
  std::optional<std::string> name;
  std::optional<std::string> comment;
  struct DateTime {
    uint16_t year = 0;
    uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0;
    uint32_t microsecond = 0;
  };
  std::optional<DateTime> time;
  struct Event {
    std::string type;  // "FDIN"
    uint32_t encoder_position = 0;
    uint32_t time_us = 0;
    int32_t angle = 0;
  };
  std::optional<Event> event;
};

// The device status as the driver takes it.
enum class DeviceStatus { kOk, kWarning, kError };
DeviceStatus ClassifyDeviceStatus(const LmdScanData& scan);

// Decodes the whole payload "sSN LMDscandata ..." (or "sRA ..."). Counts
// and sizes are checked before anything is allocated (every channel's count
// against the bytes or tokens left); DATA_LOSS names the field. The tail is
// optional: a telegram that ends after the 8-bit channels decodes.
absl::StatusOr<LmdScanData> DecodeLmdScanData(Dialect dialect, absl::string_view payload);

// The inverse (used by the emulator): the whole payload. `decimal` writes
// CoLa-A integers as +N / -N, which devices may also send.
std::string EncodeLmdScanData(Dialect dialect, const LmdScanData& scan, bool decimal = false);

// The spot-to-spot frequency in Hz: the field is in 100 Hz, but some
// firmware reports Hz; values above 10 000 are divided by 100 as
// sick_scan_xd does (◐ one source).
double MeasurementFrequencyHz(const LmdScanData& scan);

// The first channel of that name in either block, or null.
const LmdChannel* FindChannel(const LmdScanData& scan, absl::string_view content);

struct ScanConversion {
  // Returns below this are not distances: real captures carry 1, 2 and 3 mm
  // codes (device-protocols.md §D8); drivers use 0.05 m for TiM and LMS1xx.
  double range_min_m = 0.05;
  double range_max_m = 25.0;
};

// DIST1 (and RSSI1 for intensities, from whichever block holds it) as a
// scan in the robot frame: SICK's 90° is straight ahead, so angles are
// shifted by -90° with the index order kept (as all three ROS drivers do).
// A raw 0 is "no echo / invalid" and so are values below range_min_m:
// both NaN, unknown rather than free, since SICK does not say which codes
// mean "nothing in range". Beam i's time offset is i / measurement
// frequency. acquisition_time is left to the caller. FAILED_PRECONDITION
// without a DIST1 channel.
absl::StatusOr<LaserScan> ToLaserScan(const LmdScanData& scan, const ScanConversion& conversion);

}  // namespace legd::sick
