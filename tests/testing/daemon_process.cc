#include "tests/testing/daemon_process.h"

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "nlohmann/json.hpp"
#include "tests/testing/http_request.h"

namespace legd::testing {
namespace {

std::string JsonString(const std::string& json, const std::string& key) {
  const auto j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>()
                                                                : std::string();
}

}  // namespace

absl::StatusOr<std::unique_ptr<DaemonProcess>> DaemonProcess::Start(
    const std::string& work_dir, const std::vector<std::string>& extra_args, absl::Duration timeout,
    const std::vector<std::string>& env) {
  static int counter = 0;
  const std::string ready = absl::StrCat(work_dir, "/ready", ++counter, ".json");
  std::vector<std::string> argv = {BinaryPath("legd"),
                                   "--grpc_address=127.0.0.1:0",
                                   "--metrics_address=127.0.0.1:0",
                                   "--web_address=127.0.0.1:0",
                                   "--foxglove_address=127.0.0.1:0",
                                   absl::StrCat("--ready_file=", ready)};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  auto d = std::unique_ptr<DaemonProcess>(new DaemonProcess());
  d->process_ = std::make_unique<Subprocess>(argv, work_dir, env);
  const absl::Time deadline = absl::Now() + timeout;
  while (absl::Now() < deadline) {
    const std::string json = ReadFile(ready);
    if (!json.empty()) {
      d->grpc_address_ = JsonString(json, "grpc_address");
      d->metrics_address_ = JsonString(json, "metrics_address");
      d->foxglove_address_ = JsonString(json, "foxglove_address");
      return d;
    }
    if (!d->process_->Running()) {
      return absl::InternalError(
          absl::StrCat("legd exited before serving; stderr:\n", d->process_->Stderr()));
    }
    absl::SleepFor(absl::Milliseconds(20));
  }
  return absl::DeadlineExceededError(absl::StrCat("legd not serving after ",
                                                  absl::FormatDuration(timeout), "; stderr:\n",
                                                  d->process_->Stderr()));
}

absl::StatusOr<std::string> HttpGet(const std::string& url, absl::Duration timeout) {
  auto r = HttpRequest("GET", url, {}, "", timeout);
  if (!r.ok()) return r.status();
  if (r->status != 200) return absl::InternalError(absl::StrCat("GET ", url, ": HTTP ", r->status));
  return r->body;
}

}  // namespace legd::testing
