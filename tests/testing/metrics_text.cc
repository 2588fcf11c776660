#include "tests/testing/metrics_text.h"

#include <sstream>

#include "tests/testing/daemon_process.h"

namespace legd::testing {

std::map<std::string, double> ParseMetrics(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t sp = line.rfind(' ');
    if (sp == std::string::npos) continue;
    out[line.substr(0, sp)] = std::stod(line.substr(sp + 1));
  }
  return out;
}

absl::StatusOr<std::map<std::string, double>> ScrapeMetrics(const std::string& metrics_address) {
  auto body = HttpGet("http://" + metrics_address + "/metrics", absl::Seconds(5));
  if (!body.ok()) return body.status();
  return ParseMetrics(*body);
}

}  // namespace legd::testing
