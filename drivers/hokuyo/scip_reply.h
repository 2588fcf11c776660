#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/laser_scan.h"
#include "drivers/hokuyo/scan_command.h"
#include "drivers/hokuyo/scip_codec.h"

namespace legd::hokuyo {

// Decoders for the replies a driver reads (§C3, §C4), over ScipReply.
// Pure, like the codec.

// VV/PP/II payload lines "KEY:value;" by key (parse by key, never by line
// order, §C3). A line without ':' or the closing ';' is DATA_LOSS.
absl::StatusOr<std::map<std::string, std::string>> ParseKeyValues(const ScipReply& reply);

// PP: the sensor's geometry, read at start-up rather than assumed (§C9).
struct SensorParameters {
  std::string model;    // MODL
  int dmin_mm = 20;     // DMIN: smallest distance reported as valid
  int dmax_mm = 30000;  // DMAX: largest
  int ares = 1440;      // ARES: steps per revolution
  int amin = 0;         // AMIN: first measurable step
  int amax = 1080;      // AMAX: last
  int afrt = 540;       // AFRT: straight ahead
  int scan_rpm = 2400;  // SCAN: motor speed

  // θ = (step − AFRT)·2π/ARES, counter-clockwise from straight ahead (§C7).
  double StepAngleRad(double step) const;
  double step_time_s() const { return 60.0 / (static_cast<double>(scan_rpm) * ares); }
  double scan_period_s() const { return 60.0 / scan_rpm; }
};
// The parameters of a PP reply (status 00). Missing keys, values that are
// not integers and inconsistent geometry are DATA_LOSS naming the key.
absl::StatusOr<SensorParameters> ParseSensorParameters(const ScipReply& reply);

// VV: who the sensor is.
struct VersionInfo {
  std::string vendor, product, firmware, protocol, serial;
  std::string Describe() const;  // "vendor product serial S fw F, PROT"
};
absl::StatusOr<VersionInfo> ParseVersionInfo(const ScipReply& reply);

// One scan reply (status 99) before it becomes a LaserScan: the raw values
// are kept, because which of them are error codes depends on the model and
// is undocumented for the UST (§C8, pitfall §C11.7).
struct RawScan {
  uint32_t timestamp_ms = 0;  // 24-bit sensor clock at step 0 (§C6)
  int remaining = 0;          // scans still to come; 0 for an endless MD (§C4)
  std::vector<uint32_t> distance_mm;
  std::vector<uint32_t> intensity;  // ME only
};
// Checks the echo against `command` (first 13 characters, §C11.3), the
// status, the timestamp line and the payload length (values concatenated
// across blocks before decoding, §C11.5). DATA_LOSS says what is wrong.
absl::StatusOr<RawScan> DecodeScanReply(const ScipReply& reply, const ScanCommand& command);

// The scan in the sensor frame. `step0`: the host time of the scan's
// timestamp, which the sensor takes at step 0 (§C6); acquisition_time is
// the first requested step's, later by start_step step times. A distance
// is valid only within DMIN..DMAX. Below DMIN is an error code: NaN,
// unknown. Above DMAX (the UST's ≈65533 where nothing is detected, one
// source only, §C8 ◐) is NaN too unless `above_dmax_is_free`, then +inf,
// which perception and the stop zone take as free space (LaserScan). No
// source confirms that these models send such values only when nothing is
// there (§C8 ✘), so free space is the caller's decision.
LaserScan ToLaserScan(const RawScan& raw, const SensorParameters& params,
                      const ScanCommand& command, absl::Time step0,
                      bool above_dmax_is_free = false);

}  // namespace legd::hokuyo
