// legctl: command-line client for legd (docs/api.md).
// Exit codes: 0 ok; 1 the daemon refused or the call failed (e.g. unknown
// track); 2 usage error; 3 the daemon is unreachable; 4 not authorised
// (missing or wrong token, control from another host without a token).

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/reflection.h"
#include "absl/flags/usage.h"
#include "absl/flags/usage_config.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/time/time.h"
#include "client/bash_completion.h"
#include "client/config_patch.h"
#include "client/frame_text.h"
#include "client/legd_client.h"
#include "client/mount_check.h"
#include "client/result_json.h"
#include "client/status_text.h"
#include "client/track_region.h"
#include "legd/version.h"

ABSL_FLAG(std::string, address, "127.0.0.1:50051",
          "legd gRPC address host:port (default: $LEGD_ADDRESS if set)");
ABSL_FLAG(double, timeout_seconds, 3.0, "Deadline for each call");
ABSL_FLAG(std::string, tls_ca_file, "", "CA certificate (PEM) that signed legd's; enables TLS");
ABSL_FLAG(std::string, tls_cert_file, "", "Client certificate (PEM), for mutual TLS");
ABSL_FLAG(std::string, tls_key_file, "", "Client private key (PEM), for mutual TLS");
ABSL_FLAG(std::string, tls_server_name, "", "Name to verify the server certificate against");
ABSL_FLAG(std::string, token_file, "",
          "File holding the bearer token for control RPCs (default: $LEGD_TOKEN_FILE if set)");
ABSL_FLAG(bool, json, false,
          "Print JSON: one object per line (watch: per frame), and on failure {\"error\": "
          "{\"code\", \"message\"}}");
ABSL_FLAG(std::string, service, "",
          "health: the service to check (e.g. legd.v1.Daemon); empty = the whole daemon");
ABSL_FLAG(int, count, 0, "watch: stop after this many frames (0 = until interrupted)");
ABSL_FLAG(double, duration_seconds, 0, "watch: stop after this long (0 = until interrupted)");
ABSL_FLAG(double, max_rate_hz, 0, "watch: at most this many frames per second (0 = all)");
ABSL_FLAG(std::string, frame, "sensor",
          "watch clusters|tracks|target, tracks, target: sensor, base or odom");
ABSL_FLAG(bool, legs_only, false, "watch clusters: only clusters classified as legs");
ABSL_FLAG(bool, confirmed_only, false,
          "tracks, watch tracks: only people in state CONFIRMED (not OCCLUDED)");
ABSL_FLAG(bool, dry_run, false, "config set: check the update and show the result; change nothing");
ABSL_FLAG(double, radius_m, 0.5,
          "mount-check: how far from the expected place a cluster may be, metres");
ABSL_FLAG(double, max_range_m, 0,
          "tracks, watch tracks: only people at most this far from the sensor, metres (0 = all)");
ABSL_FLAG(std::string, region, "",
          "tracks, watch tracks: only people inside XMIN,XMAX,YMIN,YMAX (metres in --frame); empty "
          "= everywhere");

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitUnreachable = 3;
constexpr int kExitUnauthorised = 4;

constexpr char kUsage[] =
    "legctl: command-line client for legd.\n"
    "Usage: legctl [--address=H:P] [TLS and token flags] <command>\n"
    "Commands:\n"
    "  health [--service=NAME]     exit 0 when SERVING (container health checks)\n"
    "  status [--json]             versions, uptime, components, pipeline, streams, following\n"
    "  watch scans|clusters|tracks|target|setpoints [--json] [--count=N]\n"
    "        [--duration_seconds=S] [--max_rate_hz=R] [--frame=sensor|base|odom] [--legs_only]\n"
    "        [--confirmed_only] [--max_range_m=R] [--region=XMIN,XMAX,YMIN,YMAX]\n"
    "  tracks [--frame=F] [--confirmed_only] [--max_range_m=R] [--region=...]\n"
    "                              the people after the latest scan, once\n"
    "  target [--frame=F]          the target lock now, once\n"
    "  lock <track-id>|nearest     lock onto a tracked person\n"
    "  release                     drop the lock\n"
    "  follow on|off               switch following on or off\n"
    "  estop [REASON]              emergency stop (latched; always allowed)\n"
    "  estop clear                 clear the emergency stop\n"
    "  model reload [PATH]         swap the classifier's model between scans (no PATH:\n"
    "                              its file again), e.g. one legd-train --adapt wrote\n"
    "  record start PATH.mcap      record to an MCAP file on the robot (absolute path)\n"
    "  record stop|status          finish the recording / show how it stands\n"
    "  config get [PATH]           the effective config, or the part at PATH\n"
    "                              (e.g. following.controller)\n"
    "  config set PATH=VALUE ...  [--dry_run]\n"
    "                              change settings while legd runs (following,\n"
    "                              tracker, detection: docs/operations.md)\n"
    "  mount-check X,Y [--count=N] [--radius_m=R]\n"
    "                              where legd sees a post stood X m ahead and Y m left of\n"
    "                              the base's origin: the mounting pose's error\n"
    "                              (docs/robot-setup.md); N scans, default 20, within\n"
    "                              --duration_seconds (default 10); a\n"
    "                              place behind the base after --: mount-check -- -2,0\n"
    "  completion bash             print a bash completion script\n"
    "Every command takes --json. $LEGD_ADDRESS and $LEGD_TOKEN_FILE stand for\n"
    "--address and --token_file when those are not given.\n"
    "Exit codes: 0 ok, 1 refused/failed, 2 usage, 3 unreachable, 4 not authorised.";

// The commands and the words that may follow each, for completion.
const std::vector<std::pair<std::string, std::vector<std::string>>>& Commands() {
  static const auto* commands = new std::vector<std::pair<std::string, std::vector<std::string>>>{
      {"health", {}},
      {"status", {}},
      {"watch", {"scans", "clusters", "tracks", "target", "setpoints"}},
      {"lock", {"nearest"}},
      {"release", {}},
      {"follow", {"on", "off"}},
      {"estop", {"clear"}},
      {"tracks", {}},
      {"target", {}},
      {"model", {"reload"}},
      {"record", {"start", "stop", "status"}},
      {"config", {"get", "set"}},
      {"mount-check", {}},
      {"completion", {"bash"}},
  };
  return *commands;
}

// legctl's own flags from the flag registry, so completion never misses
// one: those defined in this file, by name.
legd::client::CompletionSpec Completions() {
  legd::client::CompletionSpec spec;
  spec.commands = Commands();
  const std::string here(absl::GetFlagReflectionHandle(FLAGS_address).Filename());
  for (const auto& [name, flag] : absl::GetAllFlags()) {
    if (flag->Filename() != here) continue;
    spec.flags.emplace_back(std::string(name), !flag->IsOfType<bool>());
  }
  spec.flags.emplace_back("help", false);
  spec.flags.emplace_back("version", false);
  std::sort(spec.flags.begin(), spec.flags.end());
  spec.flag_values = {{"frame", {"sensor", "base", "odom"}}};
  return spec;
}

void PrintErrorJson(const absl::Status& s) {
  if (absl::GetFlag(FLAGS_json)) std::cout << legd::client::ErrorJson(s) << "\n";
}

int Usage(const std::string& why) {
  std::cerr << "legctl: " << why << "; see legctl --help\n";
  PrintErrorJson(absl::InvalidArgumentError(why));
  return kExitUsage;
}

// Prints `fields` as JSON with --json, else `text`.
int Done(const nlohmann::ordered_json& fields, const std::string& text) {
  std::cout << (absl::GetFlag(FLAGS_json) ? legd::client::ResultJson(fields) : text) << "\n";
  return kExitOk;
}

// Says why on stderr (and as JSON on stdout with --json); the exit code
// from the status, or `exit_code` when given.
int Fail(const absl::Status& s, std::optional<int> exit_code = std::nullopt) {
  std::cerr << "legctl: " << s.message() << "\n";
  PrintErrorJson(s);
  if (exit_code) return *exit_code;
  switch (s.code()) {
    case absl::StatusCode::kUnavailable:
    case absl::StatusCode::kDeadlineExceeded:
      return kExitUnreachable;
    case absl::StatusCode::kUnauthenticated:
    case absl::StatusCode::kPermissionDenied:
      return kExitUnauthorised;
    case absl::StatusCode::kInvalidArgument:
      return s.message().find("--") != std::string::npos ? kExitUsage : kExitFailed;
    default:
      return kExitFailed;
  }
}

int Health(legd::client::LegdClient& client) {
  using Status = grpc::health::v1::HealthCheckResponse;
  auto st = client.CheckHealth(absl::GetFlag(FLAGS_service));
  if (!st.ok()) return Fail(st.status());
  const std::string name = Status::ServingStatus_Name(*st);
  if (*st != Status::SERVING) {
    if (!absl::GetFlag(FLAGS_json)) std::cout << name << "\n";
    return Fail(absl::UnavailableError(absl::StrCat(client.address(), " is ", name)), kExitFailed);
  }
  return Done({{"status", name}}, name);
}

int Status(legd::client::LegdClient& client) {
  auto st = client.GetStatus();
  if (!st.ok()) return Fail(st.status());
  std::cout << (absl::GetFlag(FLAGS_json) ? legd::client::FormatStatusJson(*st) + "\n"
                                          : legd::client::FormatStatus(*st));
  return kExitOk;
}

int PrintLock(const absl::StatusOr<legd::v1::TargetLock>& lock) {
  if (!lock.ok()) return Fail(lock.status());
  std::cout << (absl::GetFlag(FLAGS_json) ? legd::client::FrameJson(*lock)
                                          : legd::client::FormatFrame(*lock))
            << "\n";
  return kExitOk;
}

// Prints each frame; stops after --count frames.
template <typename Msg>
legd::client::LegdClient::FrameCallback<Msg> Printer() {
  const int count = absl::GetFlag(FLAGS_count);
  const bool json = absl::GetFlag(FLAGS_json);
  return [count, json, seen = 0](const Msg& m) mutable {
    std::cout << (json ? legd::client::FrameJson(m) : legd::client::FormatFrame(m)) << std::endl;
    return count <= 0 || ++seen < count;
  };
}

// --frame as a CoordinateFrame; nullopt (after the usage message) when it is none.
std::optional<legd::v1::CoordinateFrame> FrameFlag() {
  const std::string name = absl::GetFlag(FLAGS_frame);
  if (name == "sensor") return legd::v1::FRAME_SENSOR;
  if (name == "base") return legd::v1::FRAME_BASE;
  if (name == "odom") return legd::v1::FRAME_ODOM;
  Usage(absl::StrCat("--frame must be sensor, base or odom, not '", name, "'"));
  return std::nullopt;
}

// The tracks filters of the flags into `r` (GetTracks or StreamTracks);
// false after a usage error on --region.
template <typename Request>
bool SetTrackFilter(Request* r) {
  r->set_confirmed_only(absl::GetFlag(FLAGS_confirmed_only));
  r->set_max_range_m(absl::GetFlag(FLAGS_max_range_m));
  const std::string region = absl::GetFlag(FLAGS_region);
  if (region.empty()) return true;
  auto parsed = legd::client::ParseTrackRegion(region);
  if (!parsed.ok()) {
    Usage(std::string(parsed.status().message()));
    return false;
  }
  *r->mutable_region() = *parsed;
  return true;
}

int Tracks(legd::client::LegdClient& client) {
  const auto frame = FrameFlag();
  if (!frame) return kExitUsage;
  legd::v1::GetTracksRequest r;
  r.set_frame(*frame);
  if (!SetTrackFilter(&r)) return kExitUsage;
  auto tracks = client.GetTracks(r);
  if (!tracks.ok()) return Fail(tracks.status());
  std::cout << (absl::GetFlag(FLAGS_json) ? legd::client::FrameJson(*tracks)
                                          : legd::client::FormatFrame(*tracks))
            << "\n";
  return kExitOk;
}

int ReloadModel(legd::client::LegdClient& client, const std::string& path) {
  auto r = client.ReloadModel(path);
  if (!r.ok()) return Fail(r.status());
  return Done({{"classifier", r->classifier()}, {"model", r->model()}},
              absl::StrCat("classifier ", r->classifier(), " now runs model ", r->model()));
}

int PrintRecording(const absl::StatusOr<legd::v1::RecordingStatus>& r) {
  if (!r.ok()) return Fail(r.status());
  std::string state(
      absl::StripPrefix(legd::v1::RecordingState_Name(r->state()), "RECORDING_STATE_"));
  std::string text = absl::StrCat("recording ", state);
  if (!r->path().empty()) {
    absl::StrAppend(&text, " ", r->path(), " (now ", r->current_file(), "): ", r->messages_total(),
                    " messages, ", r->bytes_on_disk(), " bytes on disk in ",
                    r->files_total() - r->files_deleted_total(), " file(s), ",
                    r->frames_dropped_total(), " frames dropped");
  }
  if (!r->error().empty()) absl::StrAppend(&text, "; error: ", r->error());
  return Done({{"state", state},
               {"path", r->path()},
               {"current_file", r->current_file()},
               {"messages_total", r->messages_total()},
               {"bytes_on_disk", r->bytes_on_disk()},
               {"bytes_written_total", r->bytes_written_total()},
               {"files_total", r->files_total()},
               {"files_deleted_total", r->files_deleted_total()},
               {"frames_dropped_total", r->frames_dropped_total()},
               {"error", r->error()}},
              text);
}

int Record(legd::client::LegdClient& client, const std::vector<std::string>& args) {
  const size_t n = args.size();
  if (n == 3 && args[1] == "start") return PrintRecording(client.StartRecording(args[2]));
  if (n == 2 && args[1] == "stop") return PrintRecording(client.StopRecording());
  if (n == 2 && args[1] == "status") {
    auto status = client.GetStatus();
    if (!status.ok()) return Fail(status.status());
    return PrintRecording(status->recording());
  }
  return Usage("record takes 'start PATH.mcap', 'stop' or 'status'");
}

int Watch(legd::client::LegdClient& client, const std::string& what) {
  const double seconds = absl::GetFlag(FLAGS_duration_seconds);
  if (seconds < 0) return Usage("--duration_seconds must be >= 0");
  const absl::Duration duration = seconds > 0 ? absl::Seconds(seconds) : absl::InfiniteDuration();
  const double rate = absl::GetFlag(FLAGS_max_rate_hz);
  const auto parsed_frame = FrameFlag();
  if (!parsed_frame) return kExitUsage;
  const legd::v1::CoordinateFrame frame = *parsed_frame;
  absl::Status s;
  if (what == "scans") {
    legd::v1::StreamScansRequest r;
    r.set_max_rate_hz(rate);
    s = client.WatchScans(r, Printer<legd::v1::Scan>(), duration);
  } else if (what == "clusters") {
    legd::v1::StreamLegClustersRequest r;
    r.set_max_rate_hz(rate);
    r.set_frame(frame);
    r.set_legs_only(absl::GetFlag(FLAGS_legs_only));
    s = client.WatchLegClusters(r, Printer<legd::v1::LegClusterFrame>(), duration);
  } else if (what == "tracks") {
    legd::v1::StreamTracksRequest r;
    r.set_max_rate_hz(rate);
    r.set_frame(frame);
    if (!SetTrackFilter(&r)) return kExitUsage;
    s = client.WatchTracks(r, Printer<legd::v1::TrackFrame>(), duration);
  } else if (what == "target") {
    legd::v1::StreamTargetLockRequest r;
    r.set_max_rate_hz(rate);
    r.set_frame(frame);
    s = client.WatchTargetLock(r, Printer<legd::v1::TargetLock>(), duration);
  } else if (what == "setpoints") {
    legd::v1::StreamVelocitySetpointsRequest r;
    r.set_max_rate_hz(rate);
    s = client.WatchVelocitySetpoints(r, Printer<legd::v1::VelocitySetpoint>(), duration);
  } else {
    return Usage(absl::StrCat("watch what? '", what,
                              "' (want scans, clusters, tracks, target or setpoints)"));
  }
  return s.ok() ? kExitOk : Fail(s);
}

int Config(legd::client::LegdClient& client, const std::vector<std::string>& args) {
  const size_t n = args.size();
  if (n >= 2 && n <= 3 && args[1] == "get") {
    auto st = client.GetStatus();
    if (!st.ok()) return Fail(st.status());
    const std::string path = n == 3 ? args[2] : "";
    auto text = legd::client::ConfigText(st->config().effective(), path);
    if (!text.ok()) return Usage(std::string(text.status().message()));
    if (absl::GetFlag(FLAGS_json)) {
      return Done(
          {{"path", path}, {"config", *text}, {"updates_total", st->config().updates_total()}}, "");
    }
    std::cout << *text;
    return kExitOk;
  }
  if (n >= 3 && args[1] == "set") {
    auto request = legd::client::ParseConfigAssignments({args.begin() + 2, args.end()});
    if (!request.ok()) return Usage(std::string(request.status().message()));
    request->set_validate_only(absl::GetFlag(FLAGS_dry_run));
    auto done = client.UpdateConfig(*request);
    if (!done.ok()) return Fail(done.status());
    std::string text = request->validate_only() ? "would set (nothing changed):\n" : "";
    std::vector<std::string> paths(request->update_mask().paths().begin(),
                                   request->update_mask().paths().end());
    for (const std::string& p : paths) {
      auto now = legd::client::ConfigText(done->effective(), p);
      if (now.ok()) absl::StrAppend(&text, *now);
    }
    if (!request->validate_only())
      absl::StrAppend(&text, "config update ", done->updates_total(), " applied");
    return Done({{"paths", paths},
                 {"validate_only", request->validate_only()},
                 {"updates_total", done->updates_total()}},
                std::string(absl::StripSuffix(text, "\n")));
  }
  return Usage("config takes 'get [PATH]' or 'set PATH=VALUE ...'");
}

int MountCheck(legd::client::LegdClient& client, const std::string& place) {
  auto at = legd::client::ParsePlace(place);
  if (!at.ok()) return Usage(std::string(at.status().message()));
  auto check =
      legd::client::MountCheck::Create(at->first, at->second, absl::GetFlag(FLAGS_radius_m));
  if (!check.ok()) return Usage(std::string(check.status().message()));
  const int count = absl::GetFlag(FLAGS_count) > 0 ? absl::GetFlag(FLAGS_count) : 20;
  legd::v1::StreamLegClustersRequest r;
  r.set_frame(legd::v1::FRAME_BASE);
  int frames = 0;
  const absl::Status s = client.WatchLegClusters(
      r,
      [&](const legd::v1::LegClusterFrame& f) {
        check->Add(f);
        return ++frames < count;
      },
      // Bounded: a daemon whose LiDAR sends nothing gets a clear answer.
      absl::GetFlag(FLAGS_duration_seconds) > 0
          ? absl::Seconds(absl::GetFlag(FLAGS_duration_seconds))
          : absl::Seconds(10));
  if (!s.ok()) return Fail(s);
  auto result = check->Finish();
  if (!result.ok()) return Fail(result.status());
  return Done(legd::client::MountCheck::Json(*result, at->first, at->second),
              legd::client::MountCheck::Describe(*result, at->first, at->second));
}

}  // namespace

// $LEGD_ADDRESS and $LEGD_TOKEN_FILE as the flags' defaults: set before
// the command line is parsed, so a flag given there wins.
void DefaultsFromEnvironment() {
  if (const char* a = std::getenv("LEGD_ADDRESS"); a != nullptr && *a != '\0')
    absl::SetFlag(&FLAGS_address, a);
  if (const char* t = std::getenv("LEGD_TOKEN_FILE"); t != nullptr && *t != '\0')
    absl::SetFlag(&FLAGS_token_file, t);
}

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(kUsage);
  absl::FlagsUsageConfig usage_config;
  usage_config.version_string = [] {
    return absl::StrCat("legctl ", legd::kVersion, " (", legd::kGitCommit, ")\n");
  };
  absl::SetFlagsUsageConfig(usage_config);
  DefaultsFromEnvironment();
  std::vector<char*> raw = absl::ParseCommandLine(argc, argv);
  std::vector<std::string> args(raw.begin() + 1, raw.end());
  if (args.empty()) return Usage("expected a command");
  if (args[0] == "completion") {
    if (args.size() != 2 || args[1] != "bash") return Usage("completion takes 'bash'");
    std::cout << legd::client::BashCompletionScript("legctl", Completions());
    return kExitOk;
  }
  const double timeout = absl::GetFlag(FLAGS_timeout_seconds);
  if (!(timeout > 0)) return Usage("--timeout_seconds must be > 0");
  if (absl::GetFlag(FLAGS_address).empty()) return Usage("--address must be host:port");
  legd::client::ConnectionOptions options;
  options.address = absl::GetFlag(FLAGS_address);
  options.timeout = absl::Seconds(timeout);
  options.tls_ca_file = absl::GetFlag(FLAGS_tls_ca_file);
  options.tls_cert_file = absl::GetFlag(FLAGS_tls_cert_file);
  options.tls_key_file = absl::GetFlag(FLAGS_tls_key_file);
  options.tls_server_name = absl::GetFlag(FLAGS_tls_server_name);
  options.token_file = absl::GetFlag(FLAGS_token_file);
  auto client_or = legd::client::LegdClient::Create(options);
  if (!client_or.ok()) return Fail(client_or.status(), kExitUsage);
  legd::client::LegdClient& client = **client_or;

  const std::string& command = args[0];
  const size_t n = args.size();
  if (command == "health" && n == 1) return Health(client);
  if (command == "status" && n == 1) return Status(client);
  if (command == "watch") {
    if (n != 2) return Usage("watch takes one of scans, clusters, tracks, target, setpoints");
    return Watch(client, args[1]);
  }
  if (command == "tracks" && n == 1) return Tracks(client);
  if (command == "target" && n == 1) {
    const auto frame = FrameFlag();
    return frame ? PrintLock(client.GetTargetLock(*frame)) : kExitUsage;
  }
  if (command == "model") {
    if ((n != 2 && n != 3) || args[1] != "reload") return Usage("model takes 'reload [PATH]'");
    return ReloadModel(client, n == 3 ? args[2] : "");
  }
  if (command == "record") return Record(client, args);
  if (command == "config") return Config(client, args);
  if (command == "mount-check") {
    if (n != 2)
      return Usage("mount-check takes the post's place X,Y in metres, e.g. 'mount-check 2.0,0'");
    return MountCheck(client, args[1]);
  }
  if (command == "lock") {
    if (n != 2) return Usage("lock takes a track id or 'nearest'");
    if (args[1] == "nearest") return PrintLock(client.LockNearest());
    uint64_t id = 0;
    if (!absl::SimpleAtoi(args[1], &id) || id == 0) {
      return Usage(absl::StrCat("lock: '", args[1],
                                "' is not a track id (a positive integer) or 'nearest'"));
    }
    return PrintLock(client.LockTarget(id));
  }
  if (command == "release" && n == 1) return PrintLock(client.ReleaseTarget());
  if (command == "follow") {
    if (n != 2 || (args[1] != "on" && args[1] != "off")) return Usage("follow takes 'on' or 'off'");
    auto on = client.SetFollowing(args[1] == "on");
    if (!on.ok()) return Fail(on.status());
    return Done({{"following", *on}}, absl::StrCat("following ", *on ? "on" : "off"));
  }
  if (command == "estop") {
    if (n == 2 && args[1] == "clear") {
      const absl::Status s = client.ClearEmergencyStop();
      if (!s.ok()) return Fail(s);
      return Done({{"emergency_stop", false}}, "emergency stop cleared");
    }
    std::string reason = "legctl";
    for (size_t i = 1; i < n; ++i) absl::StrAppend(&reason, i == 1 ? ": " : " ", args[i]);
    const absl::Status s = client.EmergencyStop(reason);
    if (!s.ok()) return Fail(s);
    return Done({{"emergency_stop", true}, {"reason", reason}}, "EMERGENCY STOP set");
  }
  return Usage(absl::StrCat("unknown command or wrong arguments: '", command, "'"));
}
