// libFuzzer target: a device's HTTP reply body through the PFSDP reply
// parser and the value accessors the driver uses.

#include <cstdint>
#include <string>

#include "drivers/r2000/pfsdp_reply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  auto reply = legd::r2000::ParsePfsdpReply("fuzz", 200, body);
  if (!reply.ok()) return 0;
  for (const char* key :
       {"handle", "port", "protocol_name", "version_major", "commands", "scan_frequency"}) {
    (void)legd::r2000::ReplyString(*reply, key);
    (void)legd::r2000::ReplyNumber(*reply, key);
  }
  return 0;
}
