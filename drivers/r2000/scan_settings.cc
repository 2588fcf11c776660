#include "drivers/r2000/scan_settings.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace legd::r2000 {

absl::Span<const int> AllowedSamplesPerScan() {
  static constexpr int kAllowed[] = {72,   90,   120,   144,   180,   240,  360,  400,  480,
                                     600,  720,  800,   900,   1200,  1440, 1680, 1800, 2100,
                                     2400, 2520, 2800,  3150,  3600,  4200, 5040, 5600, 6300,
                                     7200, 8400, 10080, 12600, 16800, 25200};
  return kAllowed;
}

absl::Status CheckScanSettings(int scan_frequency_hz, int samples_per_scan,
                               int sampling_rate_max_hz) {
  if (scan_frequency_hz < 10 || scan_frequency_hz > 50) {
    return absl::OutOfRangeError(
        absl::StrCat("scan_frequency_hz ", scan_frequency_hz, " is outside 10..50"));
  }
  const auto allowed = AllowedSamplesPerScan();
  if (std::find(allowed.begin(), allowed.end(), samples_per_scan) == allowed.end()) {
    return absl::OutOfRangeError(
        absl::StrCat("samples_per_scan ", samples_per_scan,
                     " is not one the R2000 supports (72, 90, ... 3600, 4200, 5040, ... 25200)"));
  }
  if (static_cast<int64_t>(scan_frequency_hz) * samples_per_scan > sampling_rate_max_hz) {
    return absl::OutOfRangeError(
        absl::StrCat(scan_frequency_hz, " Hz x ", samples_per_scan,
                     " samples = ", static_cast<int64_t>(scan_frequency_hz) * samples_per_scan,
                     " samples/s, above the sensor's sampling_rate_max ", sampling_rate_max_hz));
  }
  return absl::OkStatus();
}

}  // namespace legd::r2000
