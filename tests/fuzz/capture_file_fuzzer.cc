// libFuzzer target: an R2000 capture file (hex text, one packet per line)
// through the capture parser and the packet parser behind it.

#include <cstdint>
#include <sstream>
#include <string>

#include "drivers/r2000/capture_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  (void)legd::r2000::ParseCapture(in, "fuzz");
  return 0;
}
