// legctl: command-line client for legd.
//   legctl [--address=H:P] health [--service=NAME]
//   legctl [--address=H:P] status [--json]
// Exit codes: 0 ok; 1 the daemon answered but is not healthy / the call
// failed; 2 usage error; 3 the daemon is unreachable.

#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "client/daemon_client.h"
#include "client/status_text.h"

ABSL_FLAG(std::string, address, "127.0.0.1:50051", "legd gRPC address host:port");
ABSL_FLAG(double, timeout_seconds, 3.0, "Deadline for each call");
ABSL_FLAG(bool, json, false, "status: print JSON instead of text");
ABSL_FLAG(std::string, service, "",
          "health: the service to check (e.g. legd.v1.Daemon); empty = the whole daemon");

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitUnreachable = 3;

int Fail(const absl::Status& s) {
  std::cerr << "legctl: " << s.message() << "\n";
  return s.code() == absl::StatusCode::kUnavailable ||
                 s.code() == absl::StatusCode::kDeadlineExceeded
             ? kExitUnreachable
             : kExitFailed;
}

int Health(legd::client::DaemonClient& client) {
  using Status = grpc::health::v1::HealthCheckResponse;
  auto st = client.CheckHealth(absl::GetFlag(FLAGS_service));
  if (!st.ok()) return Fail(st.status());
  const std::string name = Status::ServingStatus_Name(*st);
  std::cout << name << "\n";
  if (*st != Status::SERVING) {
    std::cerr << "legctl: " << client.address() << " is " << name << "\n";
    return kExitFailed;
  }
  return kExitOk;
}

int Status(legd::client::DaemonClient& client) {
  auto st = client.GetStatus();
  if (!st.ok()) return Fail(st.status());
  std::cout << (absl::GetFlag(FLAGS_json) ? legd::client::FormatStatusJson(*st)
                                          : legd::client::FormatStatus(*st));
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "legctl: command-line client for legd.\n"
      "Usage: legctl [--address=H:P] [--timeout_seconds=S] <command>\n"
      "Commands:\n"
      "  health [--service=NAME]  exit 0 when SERVING (used by container health checks)\n"
      "  status [--json]          versions, uptime, config and component states");
  std::vector<char*> args = absl::ParseCommandLine(argc, argv);
  if (args.size() != 2) {
    std::cerr << "legctl: expected one command (health or status); see legctl --help\n";
    return kExitUsage;
  }
  const double timeout = absl::GetFlag(FLAGS_timeout_seconds);
  if (!(timeout > 0)) {
    std::cerr << "legctl: --timeout_seconds must be > 0\n";
    return kExitUsage;
  }
  legd::client::DaemonClient client(absl::GetFlag(FLAGS_address), absl::Seconds(timeout));
  const std::string command = args[1];
  if (command == "health") return Health(client);
  if (command == "status") return Status(client);
  std::cerr << "legctl: unknown command '" << command << "' (want health or status)\n";
  return kExitUsage;
}
