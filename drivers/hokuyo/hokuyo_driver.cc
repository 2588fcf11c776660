#include "drivers/hokuyo/hokuyo_driver.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "base/realtime_priority.h"
#include "base/status_macros.h"
#include "drivers/hokuyo/scip_link.h"
#include "drivers/net/socket.h"

namespace legd::hokuyo {
namespace {

constexpr absl::Duration kPoll = absl::Milliseconds(100);
constexpr int kReaderPriority = 30;  // SCHED_FIFO where allowed, as the R2000 reader
constexpr absl::Duration kStatePeriod = absl::Seconds(1);

absl::Span<const uint8_t> Bytes(const std::string& s) {
  return absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

// A reply that must be "00": anything else is the command's failure,
// reported with the command (§C2's rule: compare as a string).
absl::Status ExpectOk(const absl::StatusOr<ScipReply>& reply, absl::string_view command) {
  if (!reply.ok()) return reply.status();
  if (reply->status != "00") {
    return absl::FailedPreconditionError(
        absl::StrCat(command, " refused with status ", reply->status));
  }
  return absl::OkStatus();
}

}  // namespace

const char* PhaseName(HokuyoDriver::Phase phase) {
  switch (phase) {
    case HokuyoDriver::Phase::kStarting:
      return "starting";
    case HokuyoDriver::Phase::kStreaming:
      return "streaming";
    case HokuyoDriver::Phase::kReconnecting:
      return "reconnecting";
    case HokuyoDriver::Phase::kStopped:
      return "stopped";
  }
  return "?";
}

absl::StatusOr<std::unique_ptr<HokuyoDriver>> HokuyoDriver::Create(HokuyoOptions options,
                                                                   const Clock* clock,
                                                                   ScanCallback on_scan,
                                                                   StateCallback on_state) {
  RETURN_IF_ERROR(ValidateHokuyoOptions(options));
  return std::unique_ptr<HokuyoDriver>(
      new HokuyoDriver(std::move(options), clock, std::move(on_scan), std::move(on_state)));
}

HokuyoDriver::HokuyoDriver(HokuyoOptions options, const Clock* clock, ScanCallback on_scan,
                           StateCallback on_state)
    : options_(std::move(options)),
      clock_(clock),
      wall_(*clock),
      on_scan_(std::move(on_scan)),
      on_state_(std::move(on_state)),
      loop_(options_.backoff_initial, options_.backoff_max) {}

HokuyoDriver::~HokuyoDriver() { Stop(); }

void HokuyoDriver::Start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
}

void HokuyoDriver::Stop() {
  loop_.RequestStop();
  if (thread_.joinable()) thread_.join();
}

bool HokuyoDriver::stopping() const { return loop_.stopping(); }

HokuyoDriver::State HokuyoDriver::state() const {
  State s;
  {
    legd::MutexLock l(&mu_);
    s = state_;
  }
  s.sessions = loop_.sessions();
  return s;
}

void HokuyoDriver::Publish() {
  if (on_state_) on_state_(state());
}

void HokuyoDriver::SetPhase(Phase phase, const std::string& error) {
  {
    legd::MutexLock l(&mu_);
    state_.phase = phase;
    if (!error.empty()) state_.last_error = error;
    if (phase != Phase::kStreaming) {
      state_.scan_rate_hz = 0;
      rate_.Clear();
    }
  }
  Publish();
}

void HokuyoDriver::Run() {
  (void)RaiseThreadToRealtime(kReaderPriority);
  loop_.Run([this] { return Session(); }, [this] { return state().scans; },
            [this](const absl::Status& s) {
              SetPhase(Phase::kReconnecting, s.ok() ? "session ended" : std::string(s.message()));
            });
  SetPhase(Phase::kStopped);
}

absl::Status HokuyoDriver::Session() {
  ASSIGN_OR_RETURN(auto fd,
                   net::ConnectTcp(options_.host, options_.port, options_.connect_timeout));
  ScipLink link(std::move(fd), clock_, [this] { return stopping(); });
  SensorParameters params;
  absl::Status s = Handshake(&link, &params);
  if (s.ok()) {
    auto command = MakeCommand(params);
    s = command.ok()
            ? ExpectOk(link.Exchange(command->Text(), options_.command_timeout), command->Text())
            : command.status();
    if (s.ok()) s = Stream(&link, params, *command);
  }
  {
    legd::MutexLock l(&mu_);
    state_.stale_replies += link.stale_replies();
  }
  // Whether the sensor stops streaming by itself when its client goes is
  // not known (§C10 ✘): tell it, for the next session's sake.
  (void)link.Send("QT");
  return s;
}

absl::Status HokuyoDriver::Handshake(ScipLink* link, SensorParameters* params) {
  // A previous client may have left MD running: QT, and skip the scan
  // replies still in flight until QT's own (§C10 step 1). In time-adjust
  // mode QT is refused with 0E: leave it with TM2 first.
  ASSIGN_OR_RETURN(auto qt, link->Exchange("QT", options_.command_timeout));
  if (qt.status == "0E") {
    (void)link->Exchange("TM2", options_.command_timeout);
    RETURN_IF_ERROR(ExpectOk(link->Exchange("QT", options_.command_timeout), "QT after TM2"));
  }
  if (options_.reset_on_connect) {
    RETURN_IF_ERROR(ExpectOk(link->Exchange("RS", options_.command_timeout), "RS"));
  }
  ASSIGN_OR_RETURN(auto vv, link->Exchange("VV", options_.command_timeout));
  ASSIGN_OR_RETURN(auto version, ParseVersionInfo(vv));
  ASSIGN_OR_RETURN(auto pp, link->Exchange("PP", options_.command_timeout));
  ASSIGN_OR_RETURN(auto parsed, ParseSensorParameters(pp));
  *params = parsed;
  // II's STAT texts differ by model and are not documented for the UST
  // (§C3 ✘): it is shown, never judged.
  std::string stat;
  if (auto ii = link->Exchange("II", options_.command_timeout); ii.ok()) {
    auto kv = ParseKeyValues(*ii);
    stat = kv.ok() && kv->count("STAT") ? kv->at("STAT") : absl::StrCat("II status ", ii->status);
  } else if (ii.status().code() == absl::StatusCode::kCancelled) {
    return ii.status();
  } else {
    stat = absl::StrCat("II: ", ii.status().message());
  }
  legd::MutexLock l(&mu_);
  state_.device = version.Describe();
  state_.parameters = *params;
  state_.sensor_status = stat;
  return absl::OkStatus();
}

absl::StatusOr<ScanCommand> HokuyoDriver::MakeCommand(const SensorParameters& params) const {
  ScanCommand c;
  c.intensities = options_.intensities;
  c.start_step = options_.start_step < 0 ? params.amin : options_.start_step;
  c.end_step = options_.end_step < 0 ? params.amax : options_.end_step;
  c.cluster = options_.cluster;
  if (!(c.start_step >= params.amin && c.end_step <= params.amax && c.start_step <= c.end_step)) {
    return absl::FailedPreconditionError(absl::StrCat("steps ", c.start_step, "..", c.end_step,
                                                      " are outside this sensor's ", params.amin,
                                                      "..", params.amax));
  }
  return c;
}

void HokuyoDriver::Account(const State& before, const HokuyoStream& stream) {
  legd::MutexLock l(&mu_);
  state_.stream = before.stream + stream.counters();
  if (!stream.last_error().empty()) state_.last_reply_error = stream.last_error();
}

void HokuyoDriver::CountScan(MonoTime arrival) {
  legd::MutexLock l(&mu_);
  ++state_.scans;
  rate_.Add(arrival);
  state_.scan_rate_hz = rate_.hz();
}

absl::Status HokuyoDriver::Stream(ScipLink* link, const SensorParameters& params,
                                  const ScanCommand& command) {
  HokuyoStream stream(params, command, options_.above_dmax_is_free);
  // Counters are cumulative over sessions; this session's parts add on.
  const State before = state();
  // Bytes that came with the ack belong to the stream already, and arrived
  // with it.
  std::string bytes = link->TakeBuffered();
  MonoTime now = clock_->Monotonic();
  ScipLink::ReadTimes read_times = link->last_read().value_or(ScipLink::ReadTimes{now, now});
  MonoTime last_scan = read_times.arrival, last_state = now, last_refusal = now;
  uint64_t last_errors = 0, budget_base = 0;
  bool streaming = false;
  while (!stopping()) {
    // The sensor's clock is mapped by the read's return, never early; the
    // scan is aged from no later than its arrival.
    const MonoTime arrival = read_times.arrival;
    stream.Add(Bytes(bytes), wall_.At(read_times.returned), [&](LaserScan scan) {
      scan.sequence += before.scans;  // the stream numbers this session's scans from 0
      CountScan(arrival);
      last_scan = arrival;
      on_scan_(std::move(scan), arrival);
    });
    Account(before, stream);
    if (now - last_scan > options_.data_timeout) {
      return absl::DeadlineExceededError(absl::StrCat("no complete scan for ",
                                                      absl::FormatDuration(now - last_scan),
                                                      " (stream stalled or cable pulled)"));
    }
    // The error budget, as urg_node2 keeps it: the count is forgotten once
    // error_window passes without a refusal, and more than error_limit
    // ends the session.
    const uint64_t errors = stream.counters().errors();
    if (errors != last_errors) {
      last_errors = errors;
      last_refusal = now;
    } else if (now - last_refusal >= options_.error_window) {
      budget_base = errors;
    }
    if (errors - budget_base > static_cast<uint64_t>(options_.error_limit)) {
      return absl::DataLossError(absl::StrCat(errors - budget_base, " scan replies refused, none ",
                                              absl::FormatDuration(options_.error_window),
                                              " apart, reconnecting (last: ", stream.last_error(),
                                              ")"));
    }
    if (!streaming && stream.counters().scans > 0) {
      streaming = true;
      SetPhase(Phase::kStreaming);
      last_state = now;
    } else if (now - last_state > kStatePeriod) {
      last_state = now;
      Publish();
    }
    bytes.clear();
    ASSIGN_OR_RETURN(auto read, link->ReadSome(kPoll, &bytes));
    now = clock_->Monotonic();
    if (read.has_value()) {
      read_times = *read;
      now = read_times.returned;
    }
  }
  return absl::OkStatus();
}

}  // namespace legd::hokuyo
