#pragma once

#include <string>

#include "gtest/gtest.h"
#include "sim/scenario_loader.h"

namespace legd::sim::testing {

// A scenario from the text of its fields (name "t" added); a test failure
// and an empty scenario when it does not parse.
inline v1::Scenario ScenarioFromText(const std::string& text) {
  auto s = ParseScenario("name: \"t\" " + text, "<test>");
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? *s : v1::Scenario();
}

}  // namespace legd::sim::testing
