#include "drivers/sick/sick_scan_stream.h"

#include "absl/strings/str_cat.h"

namespace legd::sick {
namespace {

std::string StatusText(const LmdScanData& d) {
  return absl::StrCat(absl::Hex(d.device_status[0], absl::kZeroPad2), " ",
                      absl::Hex(d.device_status[1], absl::kZeroPad2));
}

}  // namespace

SickScanStream::Counters SickScanStream::Counters::operator+(const Counters& o) const {
  Counters c;
  c.telegrams = telegrams + o.telegrams;
  c.invalid_telegrams = invalid_telegrams + o.invalid_telegrams;
  c.scans = scans + o.scans;
  c.error_scans = error_scans + o.error_scans;
  c.warning_scans = warning_scans + o.warning_scans;
  c.lost_scans = lost_scans + o.lost_scans;
  c.resyncs = resyncs + o.resyncs;
  c.bad_checksums = bad_checksums + o.bad_checksums;
  return c;
}

SickScanStream::Counters SickScanStream::counters() const {
  Counters c = c_;
  c.resyncs = framer_.resyncs();
  c.bad_checksums = framer_.bad_checksums();
  return c;
}

void SickScanStream::Add(absl::Span<const uint8_t> bytes, absl::Time wall, const OnScan& on_scan,
                         const OnTelegram& on_other) {
  framer_.Append(bytes);
  while (framer_.Next(&payload_)) {
    ++c_.telegrams;
    auto t = ParseTelegram(framer_.dialect(), payload_);
    if (!t.ok()) {
      ++c_.invalid_telegrams;
      last_invalid_ = std::string(t.status().message());
      continue;
    }
    if ((t->type == "sSN" || t->type == "sRA") && t->name == "LMDscandata") {
      Scan(payload_, wall, on_scan);
    } else if (on_other) {
      on_other(*t);
    }
  }
}

void SickScanStream::Scan(const std::string& payload, absl::Time wall, const OnScan& on_scan) {
  auto d = DecodeLmdScanData(framer_.dialect(), payload);
  if (!d.ok()) {
    ++c_.invalid_telegrams;
    last_invalid_ = std::string(d.status().message());
    return;
  }
  // The telegram counter counts output telegrams: a gap is scans the
  // device sent that never arrived (or it skipped them itself).
  if (have_counter_) {
    const uint16_t gap = static_cast<uint16_t>(d->telegram_counter - last_telegram_counter_ - 1);
    if (gap < 1000) c_.lost_scans += gap;  // larger: a restart, not losses
  }
  have_counter_ = true;
  last_telegram_counter_ = d->telegram_counter;
  clock_.Observe(d->time_of_transmission_us, wall);
  const DeviceStatus status = ClassifyDeviceStatus(*d);
  if (status == DeviceStatus::kError) {
    // The device says its own data are bad: not a scan to move on.
    ++c_.error_scans;
    last_status_ = StatusText(*d);
    return;
  }
  auto scan = ToLaserScan(*d, conversion_);
  if (!scan.ok()) {
    ++c_.invalid_telegrams;
    last_invalid_ = std::string(scan.status().message());
    return;
  }
  if (status == DeviceStatus::kWarning) {
    ++c_.warning_scans;
    last_status_ = StatusText(*d);
  }
  scan->sequence = d->scan_counter;
  scan->acquisition_time = clock_.ToHost(d->time_since_startup_us, wall);
  ++c_.scans;
  on_scan(*std::move(scan));
}

}  // namespace legd::sick
