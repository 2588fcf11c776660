#pragma once

#include <cstddef>
#include <string>

#include "absl/status/statusor.h"

namespace legd::common {

// `bytes` bytes from the kernel's CSPRNG (getrandom(2), which blocks only
// until the pool is first seeded at boot), as lower-case hex: secrets that
// must not be guessed, such as the live view's CSRF secret and its stream
// tickets. UNAVAILABLE when the kernel refuses.
absl::StatusOr<std::string> SecureRandomHex(size_t bytes);

}  // namespace legd::common
