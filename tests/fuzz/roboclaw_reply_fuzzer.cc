// libFuzzer target: bytes from the RoboClaw's serial port through the read
// reply decoder, for every reply length the driver reads.

#include <cstdint>

#include "drivers/roboclaw/packet.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const uint8_t address = data[0], command = data[1];
  const absl::Span<const uint8_t> reply(data + 2, size - 2);
  for (size_t n : {2, 4, 8}) {
    auto d = legd::roboclaw::DecodeReadReply(address, command, reply, n);
    if (d.ok() && d->size() >= 4) (void)legd::roboclaw::GetU32(d->data());
  }
  return 0;
}
