#include "drivers/r2000/scan_status.h"

#include <vector>

#include "absl/strings/str_join.h"

namespace legd::r2000 {
namespace {

struct Named {
  uint32_t bit;
  const char* name;
  uint32_t summarises;  // the named bits this one is the OR of
};

constexpr uint32_t kInfoBits = kNewSettings | kInvalidData | kUnstableRotation | kSkippedPackets;
constexpr uint32_t kWarningBits = kLensContaminationWarning | kLowTemperatureWarning |
                                  kHighTemperatureWarning | kDeviceOverloadWarning;
constexpr uint32_t kErrorBits =
    kLensContaminationError | kLowTemperatureError | kHighTemperatureError | kDeviceOverloadError;

constexpr Named kNames[] = {
    {kScanDataInfo, "scan_data_info", kInfoBits},
    {kNewSettings, "new_settings", 0},
    {kInvalidData, "invalid_data", 0},
    {kUnstableRotation, "unstable_rotation", 0},
    {kSkippedPackets, "skipped_packets", 0},
    {kDeviceWarning, "device_warning", kWarningBits},
    {kLensContaminationWarning, "lens_contamination_warning", 0},
    {kLowTemperatureWarning, "low_temperature_warning", 0},
    {kHighTemperatureWarning, "high_temperature_warning", 0},
    {kDeviceOverloadWarning, "device_overload_warning", 0},
    {kDeviceError, "device_error", kErrorBits},
    {kLensContaminationError, "lens_contamination_error", 0},
    {kLowTemperatureError, "low_temperature_error", 0},
    {kHighTemperatureError, "high_temperature_error", 0},
    {kDeviceOverloadError, "device_overload_error", 0},
    {kDeviceDefect, "device_defect", 0},
};

}  // namespace

std::string DescribeStatus(uint32_t flags) {
  std::vector<const char*> names;
  for (const Named& n : kNames) {
    if ((flags & n.bit) == 0) continue;
    // A summary bit says nothing more when a flag it summarises is named.
    if ((flags & n.summarises) != 0) continue;
    names.push_back(n.name);
  }
  return absl::StrJoin(names, ",");
}

}  // namespace legd::r2000
