#include "drivers/r2000/scan_assembler.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drivers/r2000/scan_status.h"

namespace legd::r2000 {
namespace {

constexpr double kTenThousandthDegToRad = M_PI / 180.0 / 10000.0;

// How far `a` is ahead of `b` in wrapping scan numbers (negative: behind).
int Ahead(uint16_t a, uint16_t b) { return static_cast<int16_t>(static_cast<uint16_t>(a - b)); }

}  // namespace

uint64_t ScanAssembler::PacketsFor(size_t points) const {
  const size_t per = points_per_packet_ > 0 ? points_per_packet_ : 1;
  return (points + per - 1) / per;
}

bool ScanAssembler::Matches(const PacketHeader& h) {
  const PacketCheck check = CheckPacket(h, settings_);
  if (check == PacketCheck::kMatches) return true;
  ++mismatched_;
  last_mismatch_ = DescribeMismatch(check, h, settings_);
  return false;
}

void ScanAssembler::Begin(Slot* slot, const ScanPacket& p, absl::Time t) {
  const PacketHeader& h = p.header;
  slot->first_after_start = !have_newest_;
  if (have_newest_) {
    // Whole scans skipped between the newest one and this one.
    const int gap = Ahead(h.scan_number, newest_scan_number_);
    if (gap > 1) lost_ += (gap - 1) * PacketsFor(h.num_points_scan);
  }
  if (!have_newest_ || Ahead(h.scan_number, newest_scan_number_) > 0)
    newest_scan_number_ = h.scan_number;
  have_newest_ = true;
  slot->active = true;
  slot->has_first_beam = false;
  slot->first = h;
  slot->seen.assign(1, false);
  slot->ranges.assign(h.num_points_scan, std::numeric_limits<float>::quiet_NaN());
  slot->intensities.assign(p.amplitude.empty() ? 0 : h.num_points_scan, 0.0f);
  slot->received = 0;
  slot->status = 0;
  slot->lo_index = slot->hi_index = h.first_index;
  slot->lo_angle = slot->hi_angle = h.first_angle;
  slot->lo_time = t;
}

std::optional<LaserScan> ScanAssembler::GiveUp(Slot* slot) {
  ++incomplete_;
  slot->active = false;
  // Joined in the middle (the first scan after start-up, its start never
  // seen): nothing was lost, and half a scan is no scan.
  if (slot->first_after_start && !slot->has_first_beam) return std::nullopt;
  lost_ += PacketsFor(slot->first.num_points_scan - slot->received);
  if (!publish_incomplete_) return std::nullopt;
  return Publish(slot);
}

std::optional<LaserScan> ScanAssembler::Publish(Slot* slot) {
  slot->active = false;
  if (StatusMakesScanUnusable(slot->status)) {
    ++flagged_;
    last_flagged_status_ = slot->status;
    return std::nullopt;
  }
  warnings_ = slot->status & kWarningStatus;
  if (warnings_ != 0) ++warned_;
  return Finish(slot);
}

LaserScan ScanAssembler::Finish(Slot* slot) {
  const PacketHeader& first = slot->first;
  LaserScan s;
  s.sequence = first.scan_number;
  // The first beam's time, from the lowest-indexed packet whatever order
  // the packets came in.
  const double beam_s = settings_.beam_interval_s();
  s.acquisition_time = slot->lo_time - absl::Seconds(slot->lo_index * beam_s);
  double inc_tenk;
  if (slot->hi_index != slot->lo_index) {
    // Measured across the scan from two packets' first_angle: exact to
    // 1e-4 degree, unlike the rounded per-packet angular_increment.
    // In 64 bits: a hostile packet's angles may be anything (found by fuzzing).
    int64_t span = int64_t{slot->hi_angle} - slot->lo_angle;
    // first_angle wraps at ±180°, so a scan that crosses it (a clockwise
    // one from the default start at -180°, or one from another start
    // angle) jumps by a full circle between the two packets.
    if (first.angular_increment > 0 && span < 0) span += 3600000;
    if (first.angular_increment < 0 && span > 0) span -= 3600000;
    inc_tenk = static_cast<double>(span) / (slot->hi_index - slot->lo_index);
  } else if (first.num_points_scan > 0 &&
             std::abs(int64_t{first.angular_increment}) * first.num_points_scan > 3590000) {
    inc_tenk = (first.angular_increment < 0 ? -3600000.0 : 3600000.0) / first.num_points_scan;
  } else {
    inc_tenk = first.angular_increment;
  }
  s.angle_increment_rad = inc_tenk * kTenThousandthDegToRad;
  s.angle_min_rad = (slot->lo_angle - inc_tenk * slot->lo_index) * kTenThousandthDegToRad;
  s.range_min_m = 0;
  s.range_max_m = 100;  // beyond the R2000's 30 m; invalid returns are NaN already
  s.ranges_m = std::move(slot->ranges);
  s.intensities = std::move(slot->intensities);
  if (beam_s > 0) {
    s.beam_time_offset_s.resize(s.ranges_m.size());
    for (size_t i = 0; i < s.ranges_m.size(); ++i)
      s.beam_time_offset_s[i] = static_cast<float>(i * beam_s);
  }
  slot->received = 0;
  return s;
}

void ScanAssembler::Keep(std::optional<LaserScan> given_up, std::optional<LaserScan>* out) {
  if (!given_up) return;
  // One packet can end two scans; only one can be returned.
  if (*out) {
    ++rejected_;
    return;
  }
  *out = std::move(given_up);
}

ScanAssembler::Slot* ScanAssembler::SlotFor(const ScanPacket& p, absl::Time t,
                                            std::optional<LaserScan>* out) {
  const PacketHeader& h = p.header;
  for (Slot& s : slots_) {
    if (!s.active || s.first.scan_number != h.scan_number) continue;
    if (h.num_points_scan != s.first.num_points_scan ||
        (h.packet_number < s.seen.size() && s.seen[h.packet_number])) {
      // Same number, different scan: a restart, or a capture replayed in a loop.
      Keep(GiveUp(&s), out);
      Begin(&s, p, t);
    }
    return &s;
  }
  const int behind = have_newest_ ? -Ahead(h.scan_number, newest_scan_number_) : 0;
  if (behind > 2) {
    // Far behind: the numbering restarted (a sensor reboot), not a late
    // packet. Start over.
    for (Slot& s : slots_) {
      if (s.active) Keep(GiveUp(&s), out);
    }
    have_newest_ = false;
  } else if (behind > 0) {
    // Older than the scans in flight: that scan was given up already.
    bool older_than_all = true;
    for (const Slot& s : slots_) {
      if (s.active && Ahead(h.scan_number, s.first.scan_number) > 0) older_than_all = false;
    }
    if (older_than_all) return nullptr;
  }
  // A scan two or more before this one is no longer among the two newest,
  // so its missing packets are not coming: give it up now rather than
  // whenever two later scans happen to be in flight at once.
  for (Slot& s : slots_) {
    if (s.active && Ahead(h.scan_number, s.first.scan_number) >= 2) Keep(GiveUp(&s), out);
  }
  // A free slot, else the one holding the oldest scan.
  Slot* slot = &slots_[0];
  for (Slot& s : slots_) {
    if (!s.active) {
      slot = &s;
      break;
    }
    if (Ahead(s.first.scan_number, slot->first.scan_number) < 0) slot = &s;
  }
  if (slot->active) Keep(GiveUp(slot), out);
  Begin(slot, p, t);
  return slot;
}

void ScanAssembler::Place(Slot* slot, const ScanPacket& p, absl::Time t) {
  const PacketHeader& h = p.header;
  if (h.packet_number >= slot->seen.size()) slot->seen.resize(h.packet_number + 1u, false);
  slot->seen[h.packet_number] = true;
  slot->status |= h.status_flags;
  if (h.first_index == 0) slot->has_first_beam = true;
  points_per_packet_ = std::max(points_per_packet_, p.distance_mm.size());
  for (size_t i = 0; i < p.distance_mm.size(); ++i) {
    const size_t k = h.first_index + i;
    slot->ranges[k] = PointRangeM(p, i);
    if (!slot->intensities.empty() && i < p.amplitude.size()) slot->intensities[k] = p.amplitude[i];
  }
  slot->received += p.distance_mm.size();
  if (h.first_index < slot->lo_index) {
    slot->lo_index = h.first_index;
    slot->lo_angle = h.first_angle;
    slot->lo_time = t;
  }
  if (h.first_index > slot->hi_index) {
    slot->hi_index = h.first_index;
    slot->hi_angle = h.first_angle;
  }
}

std::optional<LaserScan> ScanAssembler::Add(const ScanPacket& p) {
  // The sensor's clock (NTP 32.32) as it is.
  return Add(p, absl::UnixEpoch() + absl::Seconds(p.header.timestamp_s()));
}

std::optional<LaserScan> ScanAssembler::Add(const ScanPacket& p, absl::Time t) {
  const PacketHeader& h = p.header;
  if (!Matches(h)) return std::nullopt;
  if (static_cast<size_t>(h.first_index) + p.distance_mm.size() > h.num_points_scan) {
    ++rejected_;
    return std::nullopt;
  }
  std::optional<LaserScan> out;
  Slot* slot = SlotFor(p, t, &out);
  if (slot == nullptr) {
    ++rejected_;
    return std::nullopt;
  }
  Place(slot, p, t);
  if (slot->received >= slot->first.num_points_scan) {
    ++complete_;
    // A partial scan given up by this packet is dropped in favour of the
    // complete one.
    std::optional<LaserScan> complete = Publish(slot);
    if (!complete) return out;
    if (out) ++rejected_;
    return complete;
  }
  return out;
}

}  // namespace legd::r2000
