#include "drivers/sick/sick_driver.h"

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/realtime_priority.h"
#include "base/status_macros.h"
#include "drivers/net/read_dating.h"
#include "drivers/net/socket.h"
#include "drivers/sick/sopas_commands.h"

namespace legd::sick {
namespace {

constexpr absl::Duration kPoll = absl::Milliseconds(100);
constexpr int kReaderPriority = 30;  // as the R2000 reader: below the motion loop
constexpr absl::Duration kStatePeriod = absl::Seconds(1);
// Several of the largest telegrams (§D11.11: at least 64 KiB).
constexpr size_t kReadBuffer = 64 * 1024;

absl::Status SendAll(int fd, const std::string& bytes) {
  for (size_t at = 0; at < bytes.size();) {
    const ssize_t n = send(fd, bytes.data() + at, bytes.size() - at, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      return absl::UnavailableError(absl::StrCat("sending to the device: ", std::strerror(errno)));
    }
    at += static_cast<size_t>(n);
  }
  return absl::OkStatus();
}

}  // namespace

struct SickDriver::Session {
  net::UniqueFd fd;
  SickScanStream stream;
  State before;  // the counters of earlier sessions
  MonoTime last_scan;
  net::ReadDating dating;  // when what is read arrived
  uint64_t scans = 0;
  uint64_t other = 0;
  std::vector<uint8_t> buf = std::vector<uint8_t>(kReadBuffer);
};

const char* PhaseName(SickDriver::Phase phase) {
  switch (phase) {
    case SickDriver::Phase::kStarting:
      return "starting";
    case SickDriver::Phase::kStreaming:
      return "streaming";
    case SickDriver::Phase::kReconnecting:
      return "reconnecting";
    case SickDriver::Phase::kStopped:
      return "stopped";
  }
  return "?";
}

SickDriver::SickDriver(SickOptions options, const Clock* clock, ScanCallback on_scan,
                       StateCallback on_state)
    : options_(std::move(options)),
      clock_(clock),
      wall_(*clock),
      on_scan_(std::move(on_scan)),
      on_state_(std::move(on_state)),
      loop_(options_.backoff_initial, options_.backoff_max) {}

SickDriver::~SickDriver() { Stop(); }

absl::Status SickDriver::Start() {
  RETURN_IF_ERROR(ValidateSickOptions(options_));
  if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
  return absl::OkStatus();
}

void SickDriver::Stop() {
  loop_.RequestStop();
  if (thread_.joinable()) thread_.join();
}

bool SickDriver::stopping() const { return loop_.stopping(); }

SickDriver::State SickDriver::state() const {
  State s;
  {
    legd::MutexLock l(&mu_);
    s = state_;
  }
  s.sessions = loop_.sessions();
  return s;
}

void SickDriver::Publish() {
  if (on_state_) on_state_(state());
}

void SickDriver::SetPhase(Phase phase, const std::string& error) {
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

void SickDriver::Run() {
  // Scans age from their arrival; see R2000Driver::Run.
  (void)RaiseThreadToRealtime(kReaderPriority);
  loop_.Run([this] { return RunSession(); }, [this] { return state().scans; },
            [this](const absl::Status& s) {
              SetPhase(Phase::kReconnecting, s.ok() ? "session ended" : std::string(s.message()));
            });
  SetPhase(Phase::kStopped);
}

absl::Status SickDriver::RunSession() {
  ASSIGN_OR_RETURN(
      auto fd, net::ConnectTcp(options_.host, EffectivePort(options_), options_.connect_timeout));
  net::StampReceives(fd.get());
  Session s{std::move(fd),
            SickScanStream(options_.dialect, {options_.range_min_m, options_.range_max_m}), state(),
            clock_->Monotonic(), net::ReadDating(*clock_)};
  absl::Status status = Handshake(&s);
  if (status.ok()) status = Stream(&s);
  Account(s);
  // Best effort, unanswered: the registration ends with the connection
  // anyway, but a device that keeps it a while stops sending sooner.
  const std::string bye =
      FrameTelegram(options_.dialect, EventRequest(options_.dialect, "LMDscandata", false));
  (void)send(s.fd.get(), bye.data(), bye.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  return status;
}

absl::Status SickDriver::Handshake(Session* s) {
  const Dialect d = options_.dialect;
  if (options_.login_level > 0) {
    const uint8_t level = static_cast<uint8_t>(options_.login_level);
    ASSIGN_OR_RETURN(
        auto granted,
        ExchangeByte(s, SetAccessModeRequest(d, level, EffectivePasswordHash(options_)), "sMN",
                     "SetAccessMode"));
    if (granted != 1) {
      return absl::PermissionDeniedError(
          absl::StrCat("SetAccessMode level ", options_.login_level,
                       " refused (password changed on the device?)"));
    }
  }
  ASSIGN_OR_RETURN(auto ident, Exchange(s, ReadRequest(d, "DeviceIdent"), "sRN", "DeviceIdent"));
  ASSIGN_OR_RETURN(auto id, DecodeDeviceIdent(d, ident));
  {
    legd::MutexLock l(&mu_);
    state_.device = absl::StrCat("SICK ", id.type, " ", id.version, " (", DialectName(d), " on ",
                                 options_.host, ":", EffectivePort(options_), ")");
  }
  // 0 busy, 1 ready, 2 error. A recorded LMS5xx answers 0 while it
  // streams, so only 2 stops the session.
  ASSIGN_OR_RETURN(auto device_state,
                   ExchangeByte(s, ReadRequest(d, "SCdevicestate"), "sRN", "SCdevicestate"));
  if (device_state == kDeviceStateError) {
    return absl::FailedPreconditionError("the device reports an error state (SCdevicestate 2)");
  }
  if (options_.login_level > 0 && options_.start_measurement) {
    ASSIGN_OR_RETURN(auto started,
                     ExchangeByte(s, MethodRequest(d, "LMCstartmeas"), "sMN", "LMCstartmeas"));
    if (started != 0)
      return absl::FailedPreconditionError(absl::StrCat("LMCstartmeas answered ", started));
    ASSIGN_OR_RETURN(auto run, ExchangeByte(s, MethodRequest(d, "Run"), "sMN", "Run"));
    if (run != 1) return absl::FailedPreconditionError(absl::StrCat("Run answered ", run));
  }
  ASSIGN_OR_RETURN(auto registered,
                   ExchangeByte(s, EventRequest(d, "LMDscandata", true), "sEN", "LMDscandata"));
  if (registered != 1) return absl::FailedPreconditionError("sEN LMDscandata 1 answered 0");
  return absl::OkStatus();
}

absl::StatusOr<uint8_t> SickDriver::ExchangeByte(Session* s, const std::string& payload,
                                                 absl::string_view type, absl::string_view name) {
  ASSIGN_OR_RETURN(auto answer, Exchange(s, payload, type, name));
  return DecodeByteResult(options_.dialect, answer);
}

absl::StatusOr<Telegram> SickDriver::Exchange(Session* s, const std::string& payload,
                                              absl::string_view type, absl::string_view name) {
  RETURN_IF_ERROR(SendAll(s->fd.get(), FrameTelegram(options_.dialect, payload)));
  std::optional<absl::StatusOr<Telegram>> answer;
  const auto take = [&](const Telegram& t) {
    const absl::Status c = CheckAnswer(t, type, name);
    if (absl::IsNotFound(c)) {
      ++s->other;  // an earlier answer or an event: not this request's
    } else if (!answer) {
      answer = c.ok() ? absl::StatusOr<Telegram>(t) : absl::StatusOr<Telegram>(c);
    }
  };
  const MonoTime deadline = clock_->Monotonic() + options_.answer_timeout;
  while (!answer) {
    if (stopping()) return absl::CancelledError("stopping");
    RETURN_IF_ERROR(Pump(s, take));
    if (!answer && clock_->Monotonic() > deadline) {
      return absl::DeadlineExceededError(
          absl::StrCat("no answer to ", type, " ", name, " within ",
                       absl::FormatDuration(options_.answer_timeout),
                       " (wrong dialect? the device is silent on the other one)"));
    }
  }
  return *answer;
}

absl::Status SickDriver::Pump(Session* s, const SickScanStream::OnTelegram& on_other) {
  ASSIGN_OR_RETURN(auto readable, s->dating.AwaitReadable(s->fd.get(), kPoll));
  if (!readable) return absl::OkStatus();
  const net::Received got = net::ReceiveStamped(s->fd.get(), s->buf.data(), s->buf.size());
  const ssize_t n = got.bytes;
  const int error = got.error;
  // The clock is read before anything is done with the bytes: decoding
  // must not make a scan look younger. `returned` is never before the bytes
  // came, which the device-clock mapping needs (it takes the least delay
  // seen); `arrival` never after, which ageing needs: bytes that waited
  // while this thread ran the last scan's pipeline are dated when the
  // socket was last seen empty.
  const MonoTime returned = clock_->Monotonic();
  const MonoTime arrival = s->dating.Dated(s->fd.get(), returned, got.kernel_stamp);
  if (n == 0) return absl::UnavailableError("the device closed the connection");
  if (n < 0) {
    if (error == EINTR || error == EAGAIN) return absl::OkStatus();
    return absl::UnavailableError(absl::StrCat("reading from the device: ", std::strerror(error)));
  }
  s->stream.Add(
      absl::MakeConstSpan(s->buf.data(), static_cast<size_t>(n)), wall_.At(returned),
      [&](LaserScan scan) {
        s->last_scan = arrival;
        ++s->scans;
        Account(*s);
        {
          legd::MutexLock l(&mu_);
          ++state_.scans;
          rate_.Add(arrival);
          state_.scan_rate_hz = rate_.hz();
        }
        on_scan_(std::move(scan), arrival);
      },
      on_other);
  Account(*s);
  return absl::OkStatus();
}

void SickDriver::Account(const Session& s) {
  legd::MutexLock l(&mu_);
  state_.stream = s.before.stream + s.stream.counters();
  state_.other_telegrams = s.before.other_telegrams + s.other;
  if (!s.stream.last_status().empty()) state_.device_status = s.stream.last_status();
}

absl::Status SickDriver::Stream(Session* s) {
  const MonoTime start = clock_->Monotonic();
  s->last_scan = start;
  MonoTime last_state = start;
  bool streaming = false;
  const auto other = [s](const Telegram&) { ++s->other; };
  while (!stopping()) {
    RETURN_IF_ERROR(Pump(s, other));
    const MonoTime now = clock_->Monotonic();
    if (now - s->last_scan > options_.data_timeout) {
      const SickScanStream::Counters c = s->stream.counters();
      return absl::DeadlineExceededError(absl::StrCat(
          "no scan for ", absl::FormatDuration(now - s->last_scan),
          " (stream stalled or cable pulled; ", c.error_scans,
          " scans dropped for a device error status, ", c.invalid_telegrams, " undecodable)"));
    }
    if (!streaming && s->scans > 0) {
      streaming = true;
      SetPhase(Phase::kStreaming);
      last_state = now;
    } else if (now - last_state > kStatePeriod) {
      last_state = now;
      Publish();
    }
  }
  return absl::OkStatus();
}

}  // namespace legd::sick
