#pragma once

#include <cstdint>

#include "absl/status/status.h"
#include "absl/types/span.h"

namespace legd::r2000 {

// samples_per_scan values the R2000 accepts (device-protocols.md §A7).
absl::Span<const int> AllowedSamplesPerScan();

// Checks a scan frequency (10..50 Hz, integer) and samples per scan (the
// allowed list) and that their product fits the sampling rate (252 kHz on
// the UHD variant, 84 kHz on HD). OUT_OF_RANGE says which and why.
absl::Status CheckScanSettings(int scan_frequency_hz, int samples_per_scan,
                               int sampling_rate_max_hz = 252000);

}  // namespace legd::r2000
