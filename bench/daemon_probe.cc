#include "bench/daemon_probe.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/strip.h"
#include "nlohmann/json.hpp"
#include "tests/testing/http_request.h"
#include "tests/testing/web_socket_client.h"

namespace legd::bench {

double HistogramQuantile(const std::map<std::string, double>& before,
                         const std::map<std::string, double>& after, const std::string& name,
                         double q) {
  std::vector<std::pair<double, double>> buckets;  // (upper bound, cumulative count)
  for (const auto& [key, v] : after) {
    const std::string prefix = name + "_bucket{le=\"";
    if (key.rfind(prefix, 0) != 0) continue;
    const std::string le = key.substr(prefix.size(), key.size() - prefix.size() - 2);
    double bound = std::numeric_limits<double>::infinity();
    if (le != "+Inf" && !absl::SimpleAtod(le, &bound)) continue;
    const auto b = before.find(key);
    buckets.emplace_back(bound, v - (b == before.end() ? 0 : b->second));
  }
  std::sort(buckets.begin(), buckets.end());
  if (buckets.empty() || buckets.back().second <= 0) return NAN;
  const double rank = q * buckets.back().second;
  double lo = 0, below = 0;
  for (const auto& [bound, count] : buckets) {
    if (count >= rank) {
      if (std::isinf(bound)) return lo;
      return lo + (bound - lo) * (count > below ? (rank - below) / (count - below) : 0);
    }
    lo = bound;
    below = count;
  }
  return lo;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  // Nearest rank: the smallest value with at least q of the samples at or below it.
  const double rank = std::ceil(q * static_cast<double>(v.size()));
  return v[static_cast<size_t>(std::clamp(rank - 1, 0.0, static_cast<double>(v.size() - 1)))];
}

std::string WebAddress(client::LegdClient* c) {
  auto status = c->GetStatus();
  if (!status.ok()) return "";
  for (const auto& comp : status->components()) {
    if (comp.name() == "web")
      return std::string(absl::StripSuffix(absl::StripPrefix(comp.detail(), "http://"), "/"));
  }
  return "";
}

std::thread OpenLiveView(const std::string& address, const std::atomic<bool>* stop,
                         std::atomic<uint64_t>* frames) {
  return std::thread([address, stop, frames] {
    const std::string base = "http://" + address;
    auto page = testing::HttpRequest("GET", base + "/");
    const std::string marker = "<meta name=\"legd-csrf\" content=\"";
    const size_t at = page.ok() ? page->body.find(marker) : std::string::npos;
    if (at == std::string::npos) return (void)std::fprintf(stderr, "live view: no page\n");
    const std::string secret = page->body.substr(at + marker.size(), 64);
    auto ticket = testing::HttpRequest(
        "POST", base + "/api/stream-ticket",
        {"Host: " + address, "Origin: " + base, "X-Legd-Request: 1", "X-Legd-Csrf: " + secret},
        "{}");
    if (!ticket.ok() || ticket->status != 200)
      return (void)std::fprintf(stderr, "live view: no ticket\n");
    int port = 0;
    const auto answer = nlohmann::json::parse(ticket->body, nullptr, /*allow_exceptions=*/false);
    if (!absl::SimpleAtoi(address.substr(address.rfind(':') + 1), &port) || !answer.is_object()) {
      return (void)std::fprintf(stderr, "live view: bad address or ticket\n");
    }
    auto ws = testing::WebSocketClient::Connect("127.0.0.1", static_cast<uint16_t>(port),
                                                "/ws?ticket=" + answer.value("ticket", ""),
                                                "http://127.0.0.1");
    if (!ws.ok())
      return (void)std::fprintf(stderr, "live view: %s\n",
                                std::string(ws.status().message()).c_str());
    while (!*stop && !(*ws)->closed()) {
      if ((*ws)->Next(absl::Milliseconds(200))) ++*frames;
    }
  });
}

double ProcessCpuSeconds(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return -1;
  // Fields after the command name (which may hold spaces, so find its ')'):
  // state is field 3; utime and stime are fields 14 and 15.
  const size_t close = line.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  double utime = -1, stime = -1;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14 && !absl::SimpleAtod(field, &utime)) return -1;
    if (i == 15 && !absl::SimpleAtod(field, &stime)) return -1;
  }
  if (utime < 0 || stime < 0) return -1;
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double ProcessResidentBytes(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) != 0) continue;
    double kb;
    if (absl::SimpleAtod(absl::StripSuffix(absl::StripAsciiWhitespace(line.substr(6)), " kB"), &kb))
      return kb * 1024;
  }
  return -1;
}

void EndRun(std::atomic<bool>* stop, std::vector<std::thread>* clients,
            testing::DaemonProcess* daemon, const std::string& dir) {
  *stop = true;
  for (auto& t : *clients) t.join();
  daemon->process().Signal(SIGTERM);
  daemon->process().Wait(absl::Seconds(5));
  std::filesystem::remove_all(dir);
}

int RunForEachCount(const std::vector<std::string>& counts, const std::function<int(int)>& run) {
  int rc = 0;
  for (const std::string& n : counts) {
    int count;
    if (!absl::SimpleAtoi(n, &count) || count < 0) {
      std::fprintf(stderr, "--subscribers: '%s' is not a count\n", n.c_str());
      return 2;
    }
    rc |= run(count);
  }
  return rc;
}

}  // namespace legd::bench
