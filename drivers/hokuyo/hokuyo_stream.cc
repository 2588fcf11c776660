#include "drivers/hokuyo/hokuyo_stream.h"

#include "absl/strings/str_cat.h"

namespace legd::hokuyo {
namespace {

// A scan whose timestamp is this many scan periods after the previous one
// means at least one scan went missing (a real clock jitters by a few ms).
constexpr double kGapPeriods = 1.5;

}  // namespace

HokuyoStream::Counters HokuyoStream::Counters::operator+(const Counters& o) const {
  Counters c;
  c.replies = replies + o.replies;
  c.scans = scans + o.scans;
  c.bad_replies = bad_replies + o.bad_replies;
  c.junk_blocks = junk_blocks + o.junk_blocks;
  c.error_status = error_status + o.error_status;
  c.unstable = unstable + o.unstable;
  c.other_replies = other_replies + o.other_replies;
  c.resyncs = resyncs + o.resyncs;
  c.skipped_bytes = skipped_bytes + o.skipped_bytes;
  c.timestamp_gaps = timestamp_gaps + o.timestamp_gaps;
  c.clock_resets = clock_resets + o.clock_resets;
  return c;
}

HokuyoStream::HokuyoStream(SensorParameters params, ScanCommand command, bool above_dmax_is_free)
    : params_(std::move(params)),
      command_(command),
      prefix_(command_.EchoPrefix()),
      above_dmax_is_free_(above_dmax_is_free) {}

void HokuyoStream::Add(absl::Span<const uint8_t> bytes, absl::Time wall, const OnScan& on_scan) {
  framer_.Append(bytes);
  while (framer_.Next(&block_)) OnBlock(block_, wall, on_scan);
}

HokuyoStream::Counters HokuyoStream::counters() const {
  Counters c = counters_;
  c.resyncs += framer_.resyncs();
  c.skipped_bytes += framer_.skipped_bytes();
  return c;
}

bool HokuyoStream::Ours(ScipReply* reply) {
  if (reply->echo.compare(0, prefix_.size(), prefix_) == 0) return true;
  // Printable garbage glued to the echo: the framer cannot tell it from
  // the echo, but we know which echo to expect.
  const size_t at = reply->echo.find(prefix_);
  if (at == std::string::npos) return false;
  reply->echo.erase(0, at);
  ++counters_.resyncs;
  counters_.skipped_bytes += at;
  return true;
}

bool HokuyoStream::LooksOurs(const std::string& block) const {
  const size_t echo_end = block.find('\n');
  return block.find(prefix_) < echo_end;
}

void HokuyoStream::OnBlock(const std::string& block, absl::Time wall, const OnScan& on_scan) {
  ++counters_.replies;
  auto reply = ParseScipReply(
      absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(block.data()), block.size()));
  if (!reply.ok()) {
    // A scan reply with a bad sum counts against the error budget; a junk
    // block in the stream is only skipped.
    if (LooksOurs(block)) {
      ++counters_.bad_replies;
      last_error_ = std::string(reply.status().message());
    } else {
      ++counters_.junk_blocks;
    }
    return;
  }
  if (!Ours(&*reply)) {
    ++counters_.other_replies;
    return;
  }
  if (reply->status == "99") {
    OnScanReply(*reply, wall, on_scan);
  } else if (reply->status == "00") {
    ++counters_.other_replies;  // the ack that precedes the scans (§C4)
  } else if (reply->status == "0M") {
    ++counters_.unstable;
  } else {
    ++counters_.error_status;
    last_error_ = absl::StrCat(reply->Command(), " scan reply status ", reply->status);
  }
}

void HokuyoStream::OnScanReply(const ScipReply& reply, absl::Time wall, const OnScan& on_scan) {
  auto raw = DecodeScanReply(reply, command_);
  if (!raw.ok()) {
    ++counters_.bad_replies;
    last_error_ = std::string(raw.status().message());
    return;
  }
  const int64_t ms = unwrapper_.Unwrap(raw->timestamp_ms);
  if (last_unwrapped_) {
    const int64_t step = ms - *last_unwrapped_;
    // Scans never go back in time: the sensor's clock was zeroed. Map it
    // afresh at once rather than let the old offset stamp scans early.
    if (step < 0) {
      ++counters_.clock_resets;
      clock_ = r2000::SensorClock();
    } else if (step > kGapPeriods * (command_.interval + 1) * params_.scan_period_s() * 1000) {
      ++counters_.timestamp_gaps;
    }
  }
  last_unwrapped_ = ms;
  last_ts_ = raw->timestamp_ms;
  const double sensor_s = static_cast<double>(ms) / 1000.0;
  clock_.Observe(sensor_s, wall);
  LaserScan scan =
      ToLaserScan(*raw, params_, command_, clock_.ToHost(sensor_s, wall), above_dmax_is_free_);
  scan.sequence = counters_.scans++;
  on_scan(std::move(scan));
}

}  // namespace legd::hokuyo
