#include "drivers/roboclaw/packet.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace legd::roboclaw {

uint16_t Crc16(absl::Span<const uint8_t> bytes, uint16_t crc) {
  for (uint8_t b : bytes) {
    crc ^= static_cast<uint16_t>(b) << 8;
    for (int i = 0; i < 8; ++i)
      crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021)
                           : static_cast<uint16_t>(crc << 1);
  }
  return crc;
}

void PutU16(std::vector<uint8_t>* out, uint16_t v) {
  out->push_back(static_cast<uint8_t>(v >> 8));
  out->push_back(static_cast<uint8_t>(v));
}
void PutU32(std::vector<uint8_t>* out, uint32_t v) {
  PutU16(out, static_cast<uint16_t>(v >> 16));
  PutU16(out, static_cast<uint16_t>(v));
}
uint16_t GetU16(const uint8_t* p) { return static_cast<uint16_t>(p[0] << 8 | p[1]); }
uint32_t GetU32(const uint8_t* p) { return static_cast<uint32_t>(GetU16(p)) << 16 | GetU16(p + 2); }

std::vector<uint8_t> EncodeWrite(uint8_t address, uint8_t command, absl::Span<const uint8_t> data) {
  std::vector<uint8_t> out;
  out.reserve(data.size() + 4);
  out.push_back(address);
  out.push_back(command);
  for (uint8_t b : data) out.push_back(b);
  PutU16(&out, Crc16(out));
  return out;
}

absl::StatusOr<std::vector<uint8_t>> DecodeReadReply(uint8_t address, uint8_t command,
                                                     absl::Span<const uint8_t> reply,
                                                     size_t data_bytes) {
  if (reply.size() < data_bytes + 2) {
    return absl::DataLossError(absl::StrCat("roboclaw command ", command, ": reply of ",
                                            reply.size(), " bytes, expected ", data_bytes + 2));
  }
  const uint8_t head[] = {address, command};
  const uint16_t crc = Crc16(reply.subspan(0, data_bytes), Crc16(head));
  const uint16_t got = GetU16(reply.data() + data_bytes);
  if (crc != got) {
    return absl::DataLossError(absl::StrFormat(
        "roboclaw command %d: reply CRC 0x%04X, computed 0x%04X", command, got, crc));
  }
  return std::vector<uint8_t>(reply.begin(), reply.begin() + data_bytes);
}

absl::StatusOr<int32_t> SpeedToQpps(double mps, double wheel_radius_m, double counts_per_rev,
                                    double gear_ratio) {
  const double qpps = std::round(mps / (2 * M_PI * wheel_radius_m) * counts_per_rev * gear_ratio);
  constexpr double kLo = std::numeric_limits<int32_t>::min(),
                   kHi = std::numeric_limits<int32_t>::max();
  if (!(qpps >= kLo && qpps <= kHi)) {
    return absl::InvalidArgumentError(absl::StrCat("wheel speed ", mps, " m/s is ", qpps,
                                                   " QPPS, not a number the RoboClaw takes"));
  }
  return static_cast<int32_t>(qpps);
}

double CountsToMetres(int64_t counts, double wheel_radius_m, double counts_per_rev,
                      double gear_ratio) {
  return static_cast<double>(counts) / (counts_per_rev * gear_ratio) * 2 * M_PI * wheel_radius_m;
}

}  // namespace legd::roboclaw
