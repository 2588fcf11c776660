#include "drivers/sick/lmd_scandata.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/sick/cola_reader.h"
#include "drivers/sick/cola_telegram.h"
#include "drivers/sick/cola_writer.h"

namespace legd::sick {
namespace {

constexpr double kTenThousandthDegreeToRad = M_PI / 180.0 / 10000.0;
constexpr size_t kChannelNameSize = 5;

void ReadChannels(ColaReader* r, size_t width, std::vector<LmdChannel>* out) {
  const uint16_t n = r->U16(width == 2 ? "number of 16-bit channels" : "number of 8-bit channels");
  // A channel header alone is 21 bytes in CoLa-B (6 tokens in CoLa-A).
  if (!r->Fits("channels", n, 6)) return;
  for (uint16_t c = 0; c < n && r->ok(); ++c) {
    LmdChannel ch;
    ch.content = r->Fixed("channel content", kChannelNameSize);
    ch.scale_factor = r->Float("scale factor");
    ch.scale_offset = r->Float("scale offset");
    ch.start_angle = r->I32("start angle");
    ch.angular_step = r->U16("angular step");
    const uint16_t count = r->U16("number of data");
    if (!r->Fits("channel data", count, width)) return;
    ch.data.resize(count);
    for (uint16_t i = 0; i < count; ++i) ch.data[i] = width == 2 ? r->U16("data") : r->U8("data");
    if (r->ok()) out->push_back(std::move(ch));
  }
}

void WriteChannels(ColaWriter* w, size_t width, const std::vector<LmdChannel>& channels) {
  w->U16(static_cast<uint16_t>(channels.size()));
  for (const LmdChannel& ch : channels) {
    w->Fixed(ch.content)
        .Float(ch.scale_factor)
        .Float(ch.scale_offset)
        .I32(ch.start_angle)
        .U16(ch.angular_step);
    w->U16(static_cast<uint16_t>(ch.data.size()));
    for (uint16_t v : ch.data) {
      if (width == 2) {
        w->U16(v);
      } else {
        w->U8(static_cast<uint8_t>(v));
      }
    }
  }
}

// The optional blocks after the channels, each a u16 flag. A telegram may
// end before any of them (older firmware, a truncated tail).
void ReadTail(ColaReader* r, LmdScanData* d) {
  if (r->AtEnd()) return;
  if (r->U16("position flag") != 0) {
    std::vector<float> p(6);
    for (float& v : p) v = r->Float("position");
    d->position_type = r->U8("position type");
    d->position = std::move(p);
  }
  if (r->AtEnd()) return;
  if (r->U16("name flag") != 0) d->name = r->String("name");
  if (r->AtEnd()) return;
  if (r->U16("comment flag") != 0) d->comment = r->String("comment");
  if (r->AtEnd()) return;
  if (r->U16("time flag") != 0) {
    LmdScanData::DateTime t;
    t.year = r->U16("year");
    t.month = r->U8("month");
    t.day = r->U8("day");
    t.hour = r->U8("hour");
    t.minute = r->U8("minute");
    t.second = r->U8("second");
    t.microsecond = r->U32("microsecond");
    d->time = t;
  }
  if (r->AtEnd()) return;
  if (r->U16("event flag") != 0) {
    LmdScanData::Event e;
    e.type = r->Fixed("event type", 4);
    e.encoder_position = r->U32("event encoder position");
    e.time_us = r->U32("event time");
    e.angle = r->I32("event angle");
    d->event = e;
  }
}

}  // namespace

DeviceStatus ClassifyDeviceStatus(const LmdScanData& scan) {
  // 0 OK and 2 contamination warning (◐ K1, K11); 1 error and 5
  // contamination error, and any code no source names, are errors: a
  // status the driver cannot read is not one to move the robot on.
  switch (scan.device_status[1]) {
    case 0:
      return DeviceStatus::kOk;
    case 2:
      return DeviceStatus::kWarning;
    default:
      return DeviceStatus::kError;
  }
}

absl::StatusOr<LmdScanData> DecodeLmdScanData(Dialect dialect, absl::string_view payload) {
  ASSIGN_OR_RETURN(auto t, ParseTelegram(dialect, payload));
  if ((t.type != "sSN" && t.type != "sRA") || t.name != "LMDscandata") {
    return absl::InvalidArgumentError(
        absl::StrCat("not an LMDscandata telegram: ", t.type, " ", t.name));
  }
  LmdScanData d;
  d.polled = t.type == "sRA";
  ColaReader r(dialect, t.params);
  d.version = r.U16("version");
  d.device_number = r.U16("device number");
  d.serial_number = r.U32("serial number");
  d.device_status[0] = r.U8("device status");
  d.device_status[1] = r.U8("device status");
  d.telegram_counter = r.U16("telegram counter");
  d.scan_counter = r.U16("scan counter");
  d.time_since_startup_us = r.U32("time since start-up");
  d.time_of_transmission_us = r.U32("time of transmission");
  d.input_status[0] = r.U8("input status");
  d.input_status[1] = r.U8("input status");
  d.output_status[0] = r.U8("output status");
  d.output_status[1] = r.U8("output status");
  d.reserved = r.U16("reserved");
  d.scan_frequency = r.U32("scan frequency");
  d.measurement_frequency = r.U32("measurement frequency");
  const uint16_t encoders = r.U16("number of encoders");
  if (r.Fits("encoders", encoders, 6)) {
    for (uint16_t i = 0; i < encoders && r.ok(); ++i) {
      LmdEncoder e;
      e.position = r.U32("encoder position");
      e.speed = r.U16("encoder speed");
      d.encoders.push_back(e);
    }
  }
  ReadChannels(&r, 2, &d.channels16);
  ReadChannels(&r, 1, &d.channels8);
  ReadTail(&r, &d);
  if (!r.ok()) return absl::DataLossError(absl::StrCat("LMDscandata: ", r.status().message()));
  return d;
}

std::string EncodeLmdScanData(Dialect dialect, const LmdScanData& d, bool decimal) {
  ColaWriter w(dialect, d.polled ? "sRA" : "sSN", "LMDscandata");
  w.set_decimal(decimal);
  w.U16(d.version).U16(d.device_number).U32(d.serial_number);
  w.U8(d.device_status[0]).U8(d.device_status[1]);
  w.U16(d.telegram_counter)
      .U16(d.scan_counter)
      .U32(d.time_since_startup_us)
      .U32(d.time_of_transmission_us);
  w.U8(d.input_status[0]).U8(d.input_status[1]).U8(d.output_status[0]).U8(d.output_status[1]);
  w.U16(d.reserved).U32(d.scan_frequency).U32(d.measurement_frequency);
  w.U16(static_cast<uint16_t>(d.encoders.size()));
  for (const LmdEncoder& e : d.encoders) w.U32(e.position).U16(e.speed);
  WriteChannels(&w, 2, d.channels16);
  WriteChannels(&w, 1, d.channels8);
  w.U16(d.position ? 1 : 0);
  if (d.position) {
    for (float v : *d.position) w.Float(v);
    w.U8(d.position_type);
  }
  w.U16(d.name ? 1 : 0);
  if (d.name) w.String(*d.name);
  w.U16(d.comment ? 1 : 0);
  if (d.comment) w.String(*d.comment);
  w.U16(d.time ? 1 : 0);
  if (d.time) {
    w.U16(d.time->year).U8(d.time->month).U8(d.time->day).U8(d.time->hour).U8(d.time->minute);
    w.U8(d.time->second).U32(d.time->microsecond);
  }
  w.U16(d.event ? 1 : 0);
  if (d.event)
    w.Fixed(d.event->type).U32(d.event->encoder_position).U32(d.event->time_us).I32(d.event->angle);
  return w.payload();
}

double MeasurementFrequencyHz(const LmdScanData& scan) {
  const double f = scan.measurement_frequency;
  return f > 10000 ? f : f * 100.0;
}

const LmdChannel* FindChannel(const LmdScanData& scan, absl::string_view content) {
  for (const auto* block : {&scan.channels16, &scan.channels8}) {
    for (const LmdChannel& ch : *block) {
      if (ch.content == content) return &ch;
    }
  }
  return nullptr;
}

absl::StatusOr<LaserScan> ToLaserScan(const LmdScanData& d, const ScanConversion& c) {
  const LmdChannel* dist = FindChannel(d, "DIST1");
  if (dist == nullptr) return absl::FailedPreconditionError("LMDscandata without a DIST1 channel");
  LaserScan s;
  s.angle_min_rad = dist->start_angle * kTenThousandthDegreeToRad - M_PI / 2;
  s.angle_increment_rad = dist->angular_step * kTenThousandthDegreeToRad;
  s.range_min_m = c.range_min_m;
  s.range_max_m = c.range_max_m;
  const size_t n = dist->data.size();
  s.ranges_m.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < n; ++i) {
    const uint16_t raw = dist->data[i];
    // mm, scaled: LMS5xx may send a scale factor of 2.
    const double m = (raw * static_cast<double>(dist->scale_factor) + dist->scale_offset) * 0.001;
    s.ranges_m[i] =
        raw == 0 || !std::isfinite(m) || m < c.range_min_m ? nan : static_cast<float>(m);
  }
  if (const LmdChannel* rssi = FindChannel(d, "RSSI1"); rssi != nullptr && rssi->data.size() == n) {
    s.intensities.resize(n);
    for (size_t i = 0; i < n; ++i) {
      s.intensities[i] = static_cast<float>(
          rssi->data[i] * static_cast<double>(rssi->scale_factor) + rssi->scale_offset);
    }
  }
  const double hz = MeasurementFrequencyHz(d);
  if (hz > 0) {
    s.beam_time_offset_s.resize(n);
    for (size_t i = 0; i < n; ++i)
      s.beam_time_offset_s[i] = static_cast<float>(static_cast<double>(i) / hz);
  }
  return s;
}

}  // namespace legd::sick
