// libFuzzer target, stateful: bytes from the network arrive in pieces at
// times the input chooses, through the R2000 ScanStream (framer, parser,
// packet check against the negotiated settings, status flags, assembler,
// sensor clock), as the live driver runs it; each scan becomes a frame whose arrival the daemon
// stamps (ArrivalOf) and whose setpoint - moving, at speeds taken from the input, NaN and
// infinities included - is offered to the setpoint guard. Meanwhile the wall clock steps by up to a
// day either way, and e-stops and driver faults come and go. After every piece the guard is asked
// for the wheels' command at several instants, and the rule of docs/reliability.md must hold on
// every answer:
//   a non-zero command only while the last usable data arrived less than
//   two scan periods ago on the host's monotonic clock, never during an
//   e-stop or a fault, never after shutdown, and never a non-finite one.
// Whatever the packets' headers say (frequency, timestamps, flags) must
// not matter.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

#include "drivers/bag/annotated_bag.h"
#include "drivers/r2000/scan_stream.h"
#include "server/following/setpoint_guard.h"

namespace {

using legd::MonoTime;
using legd::following::LimitReason;
using legd::following::SetpointGuard;
using legd::following::VelocitySetpoint;

// A small generator of choices, seeded by the input's tail.
struct Choices {
  uint64_t state;
  uint32_t Next() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint32_t>(state >> 33);
  }
};

double SpeedFrom(uint32_t bits) {
  switch (bits % 8) {
    case 0:
      return std::nan("");
    case 1:
      return HUGE_VAL;
    case 2:
      return -HUGE_VAL;
    default:
      return (static_cast<double>(bits >> 8) / (1 << 24) - 0.5) * 4;  // -2..2 m/s
  }
}

void Check(const SetpointGuard& g, MonoTime now, std::optional<MonoTime> last_arrival,
           absl::Duration period, bool estop, bool fault, bool shutdown) {
  const VelocitySetpoint c = g.Command(now, absl::UnixEpoch());
  const double parts[] = {c.linear_mps, c.angular_radps, c.left_wheel_mps, c.right_wheel_mps};
  for (double v : parts) {
    if (!std::isfinite(v)) std::abort();  // nothing non-finite reaches the wire
  }
  if (c.left_wheel_mps == 0 && c.right_wheel_mps == 0) return;
  if (estop || fault || shutdown) std::abort();
  if (!last_arrival) std::abort();
  if (!(now - *last_arrival < 2 * period)) std::abort();  // the rule
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The tail chooses the set-up and seeds the choices; the rest is the stream.
  uint8_t tail[8] = {};
  const size_t n_tail = std::min<size_t>(size, sizeof(tail));
  std::memcpy(tail, data + size - n_tail, n_tail);
  const size_t stream_size = size - n_tail;
  uint64_t seed;
  std::memcpy(&seed, tail, sizeof(seed));
  Choices choose{seed | 1};
  // The settings legd negotiated: 10..50 Hz, as the R2000 allows, and a
  // point count (the real captures' 5040 at 40 Hz with tail[0] = 30).
  constexpr int kSamples[] = {5040, 3600, 900, 1800, 7200, 8400};
  const legd::r2000::NegotiatedSettings settings{10 + tail[0] % 41, kSamples[tail[3] % 6]};
  const absl::Duration period = absl::Seconds(1.0 / settings.scan_frequency_hz);
  const double timeout_periods = 1.05 + (tail[1] % 90) / 100.0;  // the config's range: below 2
  SetpointGuard guard(timeout_periods);
  legd::r2000::ScanStream stream(settings, /*publish_incomplete=*/(tail[2] & 1) != 0);

  MonoTime now = MonoTime::FromEpoch(absl::Hours(100));
  absl::Duration wall_offset = absl::Hours(24 * 365 * 50);
  std::optional<MonoTime> last_arrival;
  uint64_t sequence = 0;
  bool estop = false, fault = false;
  size_t at = 0;
  while (at < stream_size) {
    // A piece of the stream arrives after a delay of 0..3 scan periods.
    const uint32_t r = choose.Next();
    now += period * ((r % 300) / 100.0);
    const size_t n = std::min<size_t>(stream_size - at, 1 + (r >> 12) % 1500);
    switch ((r >> 24) % 16) {
      case 0:
        wall_offset += absl::Seconds(static_cast<int>(choose.Next() % 172801) - 86400);
        break;
      // A new epoch: nothing offered before it may move the wheels after it.
      case 1:
        estop = !estop;
        guard.SetEmergencyStop(estop);
        last_arrival.reset();
        break;
      case 2:
        fault = !fault;
        guard.SetDriverFault(fault);
        last_arrival.reset();
        break;
      default:
        break;
    }
    const absl::Time wall_now = absl::UnixEpoch() + wall_offset + now.since_epoch();
    stream.Add(absl::MakeConstSpan(data + at, n), wall_now, [&](legd::LaserScan scan) {
      legd::ScanFrame f;
      f.scan = std::move(scan);
      f.completed_time =
          f.scan.acquisition_time +
          absl::Seconds(f.scan.beam_time_offset_s.empty() ? 0.0 : f.scan.beam_time_offset_s.back());
      // The driver stamps the read that completed the scan; sometimes a
      // source stamps nothing and the daemon stamps it on receipt.
      if (choose.Next() % 4 != 0) f.arrival = now;
      f.nominal_scan_period = period;
      MonoTime arrival = legd::ArrivalOf(f, now);
      // Now and then a date a little before the last one (a read dated by
      // the kernel's stamp after one dated by a late wake).
      if (choose.Next() % 8 == 0 && last_arrival)
        arrival = *last_arrival - absl::Microseconds(choose.Next() % 2000);
      VelocitySetpoint s;
      s.time = f.completed_time;
      // Scans numbered as the daemon numbers them, now and then one late
      // (older than the last offered).
      s.scan_sequence = choose.Next() % 8 == 0 && sequence > 1 ? sequence - 1 : ++sequence;
      s.linear_mps = SpeedFrom(choose.Next());
      s.angular_radps = SpeedFrom(choose.Next());
      s.left_wheel_mps = SpeedFrom(choose.Next());
      s.right_wheel_mps = SpeedFrom(choose.Next());
      const uint64_t epoch = guard.epoch();
      // Now and then an e-stop comes while the controller computes.
      if (choose.Next() % 16 == 0) {
        estop = !estop;
        guard.SetEmergencyStop(estop);
        last_arrival.reset();
      }
      if (guard.Offer(s, arrival, f.nominal_scan_period, epoch)) last_arrival = arrival;
    });
    at += n;
    // The motion loop asks at its own times: now, and later without data.
    for (int k = 0; k < 4; ++k) {
      Check(guard, now + period * (0.7 * k), last_arrival, period, estop, fault, false);
    }
  }
  guard.Shutdown();
  Check(guard, now, last_arrival, period, estop, fault, true);
  return 0;
}
