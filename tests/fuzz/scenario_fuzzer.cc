// libFuzzer target: a scenario file (text proto) through the scenario
// parser, the schema rules and the geometry checks.

#include <cstdint>
#include <string>

#include "sim/scenario_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)legd::sim::ParseScenario(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  return 0;
}
