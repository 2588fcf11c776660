// LMDscandata decoding on the real LMS511 CoLa-B telegram (expected values
// read off the hex at the offsets of device-protocols.md §D6, not from the
// decoder), on a CoLa-A telegram built from the TiM561/TiM551 captures'
// layout, in both number notations, and round trips through the encoder.

#include "drivers/sick/lmd_scandata.h"

#include <cmath>

#include "drivers/sick/cola_framing.h"
#include "gtest/gtest.h"
#include "tests/drivers/sick/sick_capture.h"

namespace legd::sick {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string Lms511Payload() {
  const std::string frame = testing::Lms511Frame();
  return frame.size() > 9 ? frame.substr(8, frame.size() - 9) : std::string();
}

uint32_t BigEndianAt(const std::string& p, size_t offset, size_t width) {
  uint32_t v = 0;
  for (size_t i = 0; i < width; ++i) v = v << 8 | static_cast<uint8_t>(p[offset + i]);
  return v;
}

TEST(LmdScanDataTest, DecodesTheRealLms511HeaderAsItsBytesSay) {
  const std::string p = Lms511Payload();
  ASSERT_EQ(p.size(), 3544u);
  auto d = DecodeLmdScanData(Dialect::kColaB, p);
  ASSERT_TRUE(d.ok()) << d.status();
  // Payload bytes 16.. (offsets of §D6, "B off"):
  //   16 00 00 version 0        18 00 01 device 1        20 01 14 58 56 serial
  //   24 01 00 device status    26 d3 52 telegram 54098   28 d4 d4 scan 54484
  //   30 f4 75 09 51 time since start-up   34 f4 75 a8 e6 time of transmission
  //   38 00 00 input  40 00 00 output  42 00 00 reserved
  //   44 00 00 09 c4 scan frequency 2500 (1/100 Hz)   48 00 00 02 1c 540 (100 Hz)
  //   52 00 00 no encoders      54 00 01 one 16-bit channel
  EXPECT_FALSE(d->polled);
  EXPECT_EQ(d->version, 0);
  EXPECT_EQ(d->device_number, 1);
  EXPECT_EQ(d->serial_number, 0x01145856u);
  EXPECT_EQ(d->serial_number, 18110550u);  // sick/README.md, and "SN 18110550" in LocationName
  EXPECT_EQ(d->device_status[0], 1);
  EXPECT_EQ(d->device_status[1], 0);
  EXPECT_EQ(ClassifyDeviceStatus(*d), DeviceStatus::kOk) << "01 00 on a working LMS511";
  EXPECT_EQ(d->telegram_counter, 0xd352);
  EXPECT_EQ(d->scan_counter, 54484);
  EXPECT_EQ(d->time_since_startup_us, 0xf4750951u);
  EXPECT_EQ(d->time_of_transmission_us, 0xf475a8e6u);
  // 0xa8e6 - 0x0951 = 40 853 µs: the 40.9 ms of §D6, about one 25 Hz period.
  EXPECT_EQ(d->time_of_transmission_us - d->time_since_startup_us, 40853u);
  EXPECT_EQ(d->output_status[0], 0);
  EXPECT_EQ(d->reserved, 0);
  EXPECT_EQ(d->scan_frequency, 2500u);
  EXPECT_EQ(d->measurement_frequency, 540u);
  EXPECT_DOUBLE_EQ(MeasurementFrequencyHz(*d), 54000.0);
  EXPECT_TRUE(d->encoders.empty());
  // Cross-check: the same fields straight from the bytes.
  EXPECT_EQ(d->scan_counter, BigEndianAt(p, 28, 2));
  EXPECT_EQ(d->time_since_startup_us, BigEndianAt(p, 30, 4));
  EXPECT_EQ(d->scan_frequency, BigEndianAt(p, 44, 4));
}

TEST(LmdScanDataTest, DecodesTheRealLms511ChannelsAndTail) {
  const std::string p = Lms511Payload();
  auto d = DecodeLmdScanData(Dialect::kColaB, p);
  ASSERT_TRUE(d.ok()) << d.status();
  // 16-bit block at 56: "DIST1" 3f800000 (1.0) 00000000 ffff3cb0 (-50000)
  // 0683 (1667) 0475 (1141), data from 77, two bytes a point.
  ASSERT_EQ(d->channels16.size(), 1u);
  const LmdChannel& dist = d->channels16[0];
  EXPECT_EQ(dist.content, "DIST1");
  EXPECT_EQ(dist.scale_factor, 1.0f);
  EXPECT_EQ(dist.scale_offset, 0.0f);
  EXPECT_EQ(dist.start_angle, -50000);
  EXPECT_EQ(dist.angular_step, 1667);
  ASSERT_EQ(dist.data.size(), 1141u);
  EXPECT_EQ(dist.data[0], 0x0519);  // bytes 77-78
  EXPECT_EQ(dist.data[570], BigEndianAt(p, 77 + 2 * 570, 2));
  EXPECT_EQ(dist.data[570], 913);   // bytes 1217-1218: 03 91
  EXPECT_EQ(dist.data[1140], 624);  // bytes 2357-2358: 02 70
  // 8-bit block: count at 77 + 2282 = 2359, "RSSI1" at 2361, data from 2382.
  ASSERT_EQ(d->channels8.size(), 1u);
  const LmdChannel& rssi = d->channels8[0];
  EXPECT_EQ(rssi.content, "RSSI1");
  EXPECT_EQ(rssi.start_angle, -50000);
  ASSERT_EQ(rssi.data.size(), 1141u);
  EXPECT_EQ(rssi.data[0], static_cast<uint8_t>(p[2382]));
  EXPECT_EQ(rssi.data[0], 254);
  // README: DIST 427-2912 mm, RSSI 180-254.
  EXPECT_EQ(*std::min_element(dist.data.begin(), dist.data.end()), 427);
  EXPECT_EQ(*std::max_element(dist.data.begin(), dist.data.end()), 2912);
  EXPECT_EQ(*std::min_element(rssi.data.begin(), rssi.data.end()), 180);
  // Tail, the last 21 bytes: no position, name or comment; time 07b2 01 01
  // 03 1f 1e 000e2900 = 1970-01-01 03:31:30.928000 (not synchronised; §D6
  // prints .927488, but 0x000E2900 is 928 000); no event.
  EXPECT_FALSE(d->position);
  EXPECT_FALSE(d->name);
  EXPECT_FALSE(d->comment);
  ASSERT_TRUE(d->time);
  EXPECT_EQ(d->time->year, 1970);
  EXPECT_EQ(d->time->hour, 3);
  EXPECT_EQ(d->time->minute, 31);
  EXPECT_EQ(d->time->second, 30);
  EXPECT_EQ(d->time->microsecond, 928000u);
  EXPECT_FALSE(d->event);
}

TEST(LmdScanDataTest, TheRealLms511AsALaserScan) {
  auto d = DecodeLmdScanData(Dialect::kColaB, Lms511Payload());
  ASSERT_TRUE(d.ok()) << d.status();
  auto s = ToLaserScan(*d, {});
  ASSERT_TRUE(s.ok()) << s.status();
  // SICK -5° is robot -95° (SICK's 90° is straight ahead, §D7).
  EXPECT_NEAR(s->angle_min_rad, -95.0 * kDeg, 1e-9);
  EXPECT_NEAR(s->angle_increment_rad, 0.1667 * kDeg, 1e-9);
  // The last point at -50000 + 1140 * 1667 = 1 850 380 (185.038°), robot 95.038°.
  EXPECT_NEAR(s->BeamAngle(1140), 95.038 * kDeg, 1e-9);
  ASSERT_EQ(s->ranges_m.size(), 1141u);
  EXPECT_FLOAT_EQ(s->ranges_m[0], 1.305f);
  EXPECT_FLOAT_EQ(s->ranges_m[570], 0.913f);
  EXPECT_FLOAT_EQ(s->ranges_m[1140], 0.624f);
  ASSERT_EQ(s->intensities.size(), 1141u);
  EXPECT_EQ(s->intensities[0], 254.0f);
  // 54 kHz: 18.52 µs a point, 21.1 ms for 1140 steps (190° of a 40 ms turn).
  ASSERT_EQ(s->beam_time_offset_s.size(), 1141u);
  EXPECT_FLOAT_EQ(s->beam_time_offset_s[0], 0.0f);
  EXPECT_NEAR(s->beam_time_offset_s[1140], 1140 / 54000.0, 1e-9);
}

TEST(LmdScanDataTest, TheRealLms511RoundTripsByteForByte) {
  const std::string p = Lms511Payload();
  auto d = DecodeLmdScanData(Dialect::kColaB, p);
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_EQ(EncodeLmdScanData(Dialect::kColaB, *d), p);
  // And through CoLa-A: the same values back.
  const std::string a = EncodeLmdScanData(Dialect::kColaA, *d);
  auto again = DecodeLmdScanData(Dialect::kColaA, a);
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(EncodeLmdScanData(Dialect::kColaB, *again), p);
}

// Header and footer of the real TiM561 telegram and an RSSI block as the
// TiM551 sends it (device-protocols.md §D6 composite example), three points.
const char kTimColaA[] =
    "sSN LMDscandata 1 1 1078AAA 0 0 BFD BFF CFACE0D CFAE156 0 0 1 0 0 5DC A2 0 1 DIST1 3F800000 "
    "00000000 "
    "FFF92230 D05 3 24B 0 2 1 RSSI1 3F800000 00000000 FFF92230 D05 3 9A 9D 9E 0 1 B not defined 0 "
    "0 0";

TEST(LmdScanDataTest, DecodesAColaATimTelegram) {
  auto d = DecodeLmdScanData(Dialect::kColaA, kTimColaA);
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_EQ(d->version, 1);
  EXPECT_EQ(d->serial_number, 0x1078AAAu);
  EXPECT_EQ(d->telegram_counter, 0xBFD);
  EXPECT_EQ(d->scan_counter, 0xBFF);
  // CFAE156 - CFACE0D = 4937 µs: the TiM's 3.8-4.9 ms of §D6.
  EXPECT_EQ(d->time_of_transmission_us - d->time_since_startup_us, 4937u);
  EXPECT_EQ(d->output_status[0], 1);
  EXPECT_EQ(d->scan_frequency, 1500u);        // 5DC: 15 Hz
  EXPECT_EQ(d->measurement_frequency, 162u);  // A2: 16.2 kHz
  ASSERT_EQ(d->channels16.size(), 1u);
  EXPECT_EQ(d->channels16[0].start_angle, -450000);  // FFF92230, two's complement
  EXPECT_EQ(d->channels16[0].angular_step, 3333);
  EXPECT_EQ(d->channels16[0].data, (std::vector<uint16_t>{0x24B, 0, 2}));
  ASSERT_EQ(d->channels8.size(), 1u);
  EXPECT_EQ(d->channels8[0].data, (std::vector<uint16_t>{0x9A, 0x9D, 0x9E}));
  ASSERT_TRUE(d->name);
  EXPECT_EQ(*d->name, "not defined");  // a string with a space in it
  EXPECT_FALSE(d->comment);
  EXPECT_FALSE(d->time);
  auto s = ToLaserScan(*d, {});
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->angle_min_rad, -135.0 * kDeg, 1e-9);
  EXPECT_FLOAT_EQ(s->ranges_m[0], 0.587f);
  EXPECT_TRUE(std::isnan(s->ranges_m[1])) << "0: no echo / invalid";
  EXPECT_TRUE(std::isnan(s->ranges_m[2])) << "2 mm: a code, below range_min";
  EXPECT_EQ(s->intensities, (std::vector<float>{154, 157, 158}));
  EXPECT_NEAR(s->beam_time_offset_s[2], 2 / 16200.0, 1e-9);
}

TEST(LmdScanDataTest, DecimalAndHexNotationsMayBeMixed) {
  // "+1500" for the scan frequency and "-450000" for the start angle, as
  // §D4 allows; the rest hex.
  std::string mixed = kTimColaA;
  mixed.replace(mixed.find(" 5DC "), 5, " +1500 ");
  mixed.replace(mixed.find(" FFF92230 "), 10, " -450000 ");
  auto d = DecodeLmdScanData(Dialect::kColaA, mixed);
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_EQ(d->scan_frequency, 1500u);
  EXPECT_EQ(d->channels16[0].start_angle, -450000);
  // And the encoder's decimal mode decodes to the same telegram.
  auto again =
      DecodeLmdScanData(Dialect::kColaA, EncodeLmdScanData(Dialect::kColaA, *d, /*decimal=*/true));
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(EncodeLmdScanData(Dialect::kColaA, *again), EncodeLmdScanData(Dialect::kColaA, *d));
}

TEST(LmdScanDataTest, ScaleFactorAndOffsetApply) {
  auto d = DecodeLmdScanData(Dialect::kColaA, kTimColaA);
  ASSERT_TRUE(d.ok());
  d->channels16[0].scale_factor = 2.0f;  // LMS5xx may send 40000000
  d->channels16[0].scale_offset = 10.0f;
  auto s = ToLaserScan(*d, {});
  ASSERT_TRUE(s.ok());
  EXPECT_FLOAT_EQ(s->ranges_m[0], (0x24B * 2 + 10) * 0.001f);
}

TEST(LmdScanDataTest, RssiInThe16BitBlockIsFoundByName) {
  auto d = DecodeLmdScanData(Dialect::kColaA, kTimColaA);
  ASSERT_TRUE(d.ok());
  // LMS1xx with 16-bit remission: RSSI1 second in the 16-bit block.
  LmdChannel rssi = d->channels8[0];
  rssi.data = {1000, 2000, 65535};
  d->channels16.push_back(rssi);
  d->channels8.clear();
  auto b = DecodeLmdScanData(Dialect::kColaB, EncodeLmdScanData(Dialect::kColaB, *d));
  ASSERT_TRUE(b.ok()) << b.status();
  auto s = ToLaserScan(*b, {});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->intensities, (std::vector<float>{1000, 2000, 65535}));
}

TEST(LmdScanDataTest, DeviceStatusCodes) {
  LmdScanData d;
  d.device_status[1] = 1;
  EXPECT_EQ(ClassifyDeviceStatus(d), DeviceStatus::kError);
  d.device_status[1] = 5;
  EXPECT_EQ(ClassifyDeviceStatus(d), DeviceStatus::kError);
  d.device_status[1] = 2;
  EXPECT_EQ(ClassifyDeviceStatus(d), DeviceStatus::kWarning);
  d.device_status[1] = 0;
  d.device_status[0] = 1;
  EXPECT_EQ(ClassifyDeviceStatus(d), DeviceStatus::kOk);
}

TEST(LmdScanDataTest, EveryTruncationIsAnErrorNotACrash) {
  const std::string p = Lms511Payload();
  // Cut anywhere before the tail: DATA_LOSS (the tail itself is optional).
  for (size_t n = 0; n < 3523; n += 7) {
    auto d = DecodeLmdScanData(Dialect::kColaB, p.substr(0, n));
    EXPECT_FALSE(d.ok()) << n;
  }
  // CoLa-A at every token's end (a token cut short is still a number: the
  // ETX is what says a CoLa-A telegram is whole).
  const std::string a = kTimColaA;
  for (size_t n = 0; n < a.find(" 0 1 B not"); ++n) {
    if (a[n] != ' ') continue;
    EXPECT_FALSE(DecodeLmdScanData(Dialect::kColaA, a.substr(0, n)).ok()) << n;
  }
}

TEST(LmdScanDataTest, ACorruptCountIsRejectedBeforeAllocating) {
  std::string p = Lms511Payload();
  p[77 - 2] = '\xff';  // number of DIST1 data: 0xff75, far more than the bytes left
  auto d = DecodeLmdScanData(Dialect::kColaB, p);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.status().message().find("do not fit"), std::string::npos) << d.status();
}

TEST(LmdScanDataTest, OtherTelegramsAreNotScans) {
  EXPECT_FALSE(DecodeLmdScanData(Dialect::kColaA, "sRA DeviceIdent 6 TiM561 5 V2.51").ok());
  EXPECT_FALSE(DecodeLmdScanData(Dialect::kColaA, "sFA 3").ok());
  EXPECT_FALSE(DecodeLmdScanData(Dialect::kColaA, "").ok());
}

}  // namespace
}  // namespace legd::sick
