#pragma once

#include <map>
#include <string>

#include "absl/status/statusor.h"

namespace legd::testing {

// The samples of a Prometheus text exposition: "name{labels}" -> value
// (comments and blank lines skipped).
std::map<std::string, double> ParseMetrics(const std::string& text);

// One scrape of http://METRICS_ADDRESS/metrics, parsed.
absl::StatusOr<std::map<std::string, double>> ScrapeMetrics(const std::string& metrics_address);

}  // namespace legd::testing
