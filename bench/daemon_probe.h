#pragma once

// What the daemon-level load tools (legd-motion-load, legd-load) share: the
// live view opened as its page opens it, quantiles of samples and of the
// daemon's Prometheus histograms, and the daemon's CPU time and memory from
// /proc.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "client/legd_client.h"
#include "tests/testing/daemon_process.h"

namespace legd::bench {

// The live view's address ("HOST:PORT"), from the daemon's status.
std::string WebAddress(client::LegdClient* c);

// Opens the live view as its page does (the page's secret, a stream ticket,
// the WebSocket) and counts the frames it reads on a thread until `stop`.
std::thread OpenLiveView(const std::string& address, const std::atomic<bool>* stop,
                         std::atomic<uint64_t>* frames);

// The q-quantile of samples (nearest rank: the smallest value with at
// least q of them at or below it); NaN when empty.
double Quantile(std::vector<double> v, double q);

// The q-quantile of a Prometheus histogram family `name` over what it
// counted between two scrapes, linearly interpolated within the bucket (as
// histogram_quantile does).
double HistogramQuantile(const std::map<std::string, double>& before,
                         const std::map<std::string, double>& after, const std::string& name,
                         double q);

// A process's CPU time (user + system) in seconds and its resident memory in
// bytes, from /proc/PID; negative when it cannot be read.
double ProcessCpuSeconds(int pid);
double ProcessResidentBytes(int pid);

// Ends a run: stops and joins the clients, stops the daemon (SIGTERM) and
// removes its directory.
void EndRun(std::atomic<bool>* stop, std::vector<std::thread>* clients,
            testing::DaemonProcess* daemon, const std::string& dir);

// Runs `run(n)` for each count of a --subscribers list in turn: 2 when one
// is not a count (and nothing runs after it), else the runs' results ORed.
int RunForEachCount(const std::vector<std::string>& counts, const std::function<int(int)>& run);

}  // namespace legd::bench
