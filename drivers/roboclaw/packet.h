#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace legd::roboclaw {

// RoboClaw packet serial (device-protocols.md §B2): big-endian fields,
// CRC-16/XMODEM (poly 0x1021, init 0, not reflected) sent high byte first.
// A write is [addr][cmd][data...][crc] and is acknowledged by 0xFF; a read
// request is [addr][cmd] (no CRC) and its reply [data...][crc] with the CRC
// over addr + cmd + data.
enum Command : uint8_t {
  kSetSerialTimeout = 14,
  kReadMainBattery = 24,
  kSpeedM1M2 = 37,
  kSpeedAccelM1M2 = 40,
  kReadEncoders = 78,
  kReadStatus = 90,
};
inline constexpr uint8_t kAck = 0xFF;

// Status bits of command 90 (§B2).
enum StatusBit : uint32_t {
  kEStop = 0x1,
  kTemperatureError = 0x2 | 0x4,
  kMainVoltageHigh = 0x8,
  kLogicVoltage = 0x10 | 0x20,
  kDriverFault = 0x40 | 0x80,
  kSpeedError = 0x100 | 0x200,
  kPositionError = 0x400 | 0x800,
  kCurrentError = 0x1000 | 0x2000,
};
// The bits that stop the robot (errors, not warnings).
inline constexpr uint32_t kStopBits = 0x3FFF;

uint16_t Crc16(absl::Span<const uint8_t> bytes, uint16_t crc = 0);

void PutU16(std::vector<uint8_t>* out, uint16_t v);
void PutU32(std::vector<uint8_t>* out, uint32_t v);
uint16_t GetU16(const uint8_t* p);
uint32_t GetU32(const uint8_t* p);

// [addr][cmd][data][crc_hi][crc_lo].
std::vector<uint8_t> EncodeWrite(uint8_t address, uint8_t command, absl::Span<const uint8_t> data);
// Checks a read reply of `data_bytes` data bytes plus the CRC; returns the
// data. DATA_LOSS on a short reply or a CRC mismatch.
absl::StatusOr<std::vector<uint8_t>> DecodeReadReply(uint8_t address, uint8_t command,
                                                     absl::Span<const uint8_t> reply,
                                                     size_t data_bytes);

// Wheel rim speed (m/s) to quadrature pulses per second at the motor
// encoder, and back: QPPS = v / (2π r) · counts_per_rev · gear_ratio.
// INVALID_ARGUMENT for a speed that is not finite or whose QPPS does not
// fit the command's signed 32 bits: the wire never gets a wrapped number.
absl::StatusOr<int32_t> SpeedToQpps(double mps, double wheel_radius_m, double counts_per_rev,
                                    double gear_ratio);
double CountsToMetres(int64_t counts, double wheel_radius_m, double counts_per_rev,
                      double gear_ratio);

}  // namespace legd::roboclaw
