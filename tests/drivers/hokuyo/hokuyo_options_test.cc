#include "drivers/hokuyo/hokuyo_options.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

HokuyoOptions Valid() {
  HokuyoOptions o;
  o.host = "192.168.0.10";
  return o;
}

TEST(HokuyoOptionsTest, TheDefaultsWithAHostAreValid) { EXPECT_TRUE(ValidateHokuyoOptions(Valid()).ok()); }

TEST(HokuyoOptionsTest, EachFieldOutOfRangeIsNamed) {
  struct Case {
    const char* field;
    void (*set)(HokuyoOptions*);
  };
  const Case cases[] = {
      {"host", [](HokuyoOptions* o) { o->host.clear(); }},
      {"port", [](HokuyoOptions* o) { o->port = 0; }},
      {"start_step", [](HokuyoOptions* o) { o->start_step = -2; }},
      {"end_step", [](HokuyoOptions* o) { o->end_step = 10000; }},
      {"cluster", [](HokuyoOptions* o) { o->cluster = 0; }},
      {"connect_timeout", [](HokuyoOptions* o) { o->connect_timeout = absl::ZeroDuration(); }},
      {"command_timeout", [](HokuyoOptions* o) { o->command_timeout = absl::InfiniteDuration(); }},
      {"data_timeout", [](HokuyoOptions* o) { o->data_timeout = absl::Milliseconds(10); }},
      {"error_limit", [](HokuyoOptions* o) { o->error_limit = -1; }},
      {"error_window", [](HokuyoOptions* o) { o->error_window = absl::Seconds(-1); }},
      {"backoff_initial", [](HokuyoOptions* o) { o->backoff_initial = absl::ZeroDuration(); }},
      {"backoff_max", [](HokuyoOptions* o) { o->backoff_max = absl::Milliseconds(100); }},
      {"end_step", [](HokuyoOptions* o) { o->start_step = 500; o->end_step = 400; }},
  };
  for (const Case& c : cases) {
    HokuyoOptions o = Valid();
    c.set(&o);
    const absl::Status s = ValidateHokuyoOptions(o);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.field;
    EXPECT_NE(s.message().find(c.field), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace legd::hokuyo
