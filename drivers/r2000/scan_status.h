#pragma once

#include <cstdint>
#include <string>

#include "drivers/r2000/scan_packet.h"

namespace legd::r2000 {

// What legd makes of a packet header's status_flags (device-protocols.md
// §A8, the P+F table). A scan any of whose packets carries one of these is
// no scan:
// - invalid_data (2): the device says the data's consistency is not
//   guaranteed;
// - unstable_rotation (3): the head does not turn at the set frequency, so
//   beams are not where and when the settings put them;
// - device_error (16) and the errors it is the OR of that the table names:
//   lens_contamination_error (17), low/high_temperature_error (18/19) and
//   device_overload error (20). The reference names them without saying
//   more; each is the error level of a warning of the same name (9-12), so
//   legd reads it as the device judging its own data past use, not merely
//   at risk. A consistent device sets bit 16 with any of them, and treating
//   one alone as usable would contradict that summary; naming them also
//   drops the scan from a device that sets the specific bit without it.
//   Bits 21-23 (unnamed) reach legd only through bit 16;
// - device_defect (30).
// Not grounds: new_settings (1; a change that matters shows as a settings
// mismatch or as unstable_rotation), skipped_packets (4; losses are counted
// from the packets themselves) and the warnings.
inline constexpr uint32_t kUnusableStatus =
    kInvalidData | kUnstableRotation | kDeviceError | kLensContaminationError |
    kLowTemperatureError | kHighTemperatureError | kDeviceOverloadError | kDeviceDefect;
// Warnings (8-12): the data is fine for now; surfaced, not dropped.
inline constexpr uint32_t kWarningStatus = kDeviceWarning | kLensContaminationWarning |
                                           kLowTemperatureWarning | kHighTemperatureWarning |
                                           kDeviceOverloadWarning;

inline bool StatusMakesScanUnusable(uint32_t flags) { return (flags & kUnusableStatus) != 0; }

// The named flags among `flags`, e.g. "lens_contamination_warning,
// high_temperature_warning"; summary bits (0, 8, 16) are left out when a
// flag they summarise is named. Empty when none is set.
std::string DescribeStatus(uint32_t flags);

}  // namespace legd::r2000
