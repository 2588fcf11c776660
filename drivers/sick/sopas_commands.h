#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "drivers/sick/cola_framing.h"
#include "drivers/sick/cola_telegram.h"

namespace legd::sick {

// The SOPAS requests a session sends and the answers it reads
// (device-protocols.md §D3, §D5), as payloads in either dialect (frame
// them with FrameTelegram). Requests without parameters carry no trailing
// space: `sRN LMDscandata` is 15 bytes in SICK's manual.

// User levels and their password hashes for SetAccessMode.
inline constexpr uint8_t kLevelAuthorizedClient = 3;
inline constexpr uint32_t kPasswordAuthorizedClient = 0xF4724744;  // ✔ five sources
inline constexpr uint8_t kLevelService = 4;
inline constexpr uint32_t kPasswordService = 0x81BE23AA;  // ◐ sick_scan_xd only
// The hash of a level, or 0 for a level without a documented one.
uint32_t PasswordHashFor(uint8_t level);

std::string SetAccessModeRequest(Dialect dialect, uint8_t level, uint32_t password_hash);
std::string ReadRequest(Dialect dialect, absl::string_view variable);  // sRN
std::string MethodRequest(Dialect dialect, absl::string_view method);  // sMN without arguments
std::string EventRequest(Dialect dialect, absl::string_view event, bool on);  // sEN <event> 1|0

// An sFA error answer: "sFA A" in CoLa-A, "sFA" + u16 in CoLa-B (§D3).
std::string ErrorAnswer(Dialect dialect, uint16_t code);

// The answer `t` must be to a request of `request_type` for `name`:
// the matching answer type (sMA too for a method: accepted, result later)
// and name. An sFA is the failure of the pending request
// (FAILED_PRECONDITION naming the SOPAS error); anything else is not the
// answer (NOT_FOUND: keep reading, it may be a scan).
absl::Status CheckAnswer(const Telegram& t, absl::string_view request_type, absl::string_view name);

// Decoded answers.
struct DeviceIdent {
  std::string type;     // "TiM561", "LMS10x_FieldEval"
  std::string version;  // "E V2.51-21.08.15" as sent
};
absl::StatusOr<DeviceIdent> DecodeDeviceIdent(Dialect dialect, const Telegram& answer);
// A single unsigned byte as the whole result: SetAccessMode (1 granted),
// LMCstartmeas (0 OK), Run (1 OK), SCdevicestate (0 busy, 1 ready, 2 error),
// sEA (1 registered, 0 not).
absl::StatusOr<uint8_t> DecodeByteResult(Dialect dialect, const Telegram& answer);
// A string variable: FirmwareVersion, SerialNumber, LocationName.
absl::StatusOr<std::string> DecodeStringResult(Dialect dialect, const Telegram& answer);

// sRA LMPoutputRange: per sector the angular resolution, start and stop
// angle, all in 1/10000 degree.
struct OutputRange {
  uint32_t resolution = 0;
  int32_t start_angle = 0;
  int32_t stop_angle = 0;
};
absl::StatusOr<std::vector<OutputRange>> DecodeOutputRange(Dialect dialect, const Telegram& answer);

// SCdevicestate values.
inline constexpr uint8_t kDeviceStateBusy = 0;
inline constexpr uint8_t kDeviceStateReady = 1;
inline constexpr uint8_t kDeviceStateError = 2;

}  // namespace legd::sick
