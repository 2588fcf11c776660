#pragma once

// What the RoboClaw tests share: bytes from a list, and the write deadline
// they give the port.

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "absl/time/time.h"

namespace legd::roboclaw::testing {

inline std::vector<uint8_t> Bytes(std::initializer_list<int> v) {
  std::vector<uint8_t> out;
  for (int b : v) out.push_back(static_cast<uint8_t>(b));
  return out;
}

constexpr absl::Duration kWriteTimeout = absl::Milliseconds(200);

}  // namespace legd::roboclaw::testing
