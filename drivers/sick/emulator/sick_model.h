#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"

namespace legd::sick {

// What an emulated SICK device scans like (device-protocols.md §D7, §D9).
struct SickModel {
  std::string name;         // "tim571"
  std::string device_type;  // DeviceIdent's type
  std::string version;      // DeviceIdent's version, FirmwareVersion
  uint32_t serial_number = 0;
  uint32_t scan_frequency = 1500;        // 1/100 Hz
  uint32_t measurement_frequency = 162;  // 100 Hz
  int32_t start_angle = -450000;         // 1/10000 degree, SICK frame
  uint16_t angular_step = 3333;          // 1/10000 degree
  uint16_t points = 811;
  bool rssi_16bit = false;  // RSSI1 in the 16-bit block (LMS1xx) or the 8-bit one (TiM, LMS5xx)
  double range_max_m = 25.0;
};

// TiM571: 15 Hz, 811 points of 0.3333° from -45°, 8-bit RSSI (✔).
SickModel Tim571Model();
// LMS111: 50 Hz, 541 points of 0.5° from -45°, 16-bit RSSI (✔ capture).
SickModel Lms111Model();
// LMS511: 25 Hz, 1141 points of 0.1667° from -5°, 8-bit RSSI (the real capture).
SickModel Lms511Model();
// By name: tim571, lms111, lms511.
absl::StatusOr<SickModel> SickModelByName(const std::string& name);

}  // namespace legd::sick
