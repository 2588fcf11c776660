#include "drivers/hokuyo/hokuyo_options.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

HokuyoOptions Valid() {
  HokuyoOptions o;
  o.host = "192.168.0.10";
  return o;
}

TEST(HokuyoOptionsTest, TheDefaultsWithAHostAreValid) {
  EXPECT_TRUE(ValidateHokuyoOptions(Valid()).ok());
}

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
      {"end_step",
       [](HokuyoOptions* o) {
         o->start_step = 500;
         o->end_step = 400;
       }},
  };
  for (const Case& c : cases) {
    HokuyoOptions o = Valid();
    c.set(&o);
    const absl::Status s = ValidateHokuyoOptions(o);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.field;
    EXPECT_NE(s.message().find(c.field), std::string::npos) << s;
  }
}

SourceUri Uri(const std::string& text) {
  auto u = ParseSourceUri(text);
  EXPECT_TRUE(u.ok()) << u.status();
  return *u;
}

TEST(HokuyoOptionsTest, TheUriParsesIntoOptions) {
  auto o = HokuyoOptionsFromUri(Uri("hokuyo://192.168.0.10"));
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->host, "192.168.0.10");
  EXPECT_EQ(o->port, 10940);
  EXPECT_FALSE(o->intensities);
  o = HokuyoOptionsFromUri(
      Uri("hokuyo://urg.local:10941?intensities=true&start_step=100&end_step=980&"
          "cluster=3&above_dmax_is_free=true&data_timeout_ms=800&error_limit=0"));
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->host, "urg.local");
  EXPECT_EQ(o->port, 10941);
  EXPECT_TRUE(o->intensities);
  EXPECT_EQ(o->start_step, 100);
  EXPECT_EQ(o->end_step, 980);
  EXPECT_EQ(o->cluster, 3);
  EXPECT_TRUE(o->above_dmax_is_free);
  EXPECT_EQ(o->data_timeout, absl::Milliseconds(800));
  EXPECT_EQ(o->error_limit, 0);
}

TEST(HokuyoOptionsTest, BadUrisNameTheirKey) {
  for (const auto& [uri, key] : std::vector<std::pair<std::string, std::string>>{
           {"hokuyo://fe80::1", "brackets"},
           {"hokuyo://10.0.0.1:0", "port 0"},
           {"hokuyo://10.0.0.1?cluster=100", "cluster"},
           {"hokuyo://10.0.0.1?intensities=maybe", "intensities"},
           {"hokuyo://10.0.0.1?start_step=500&end_step=400", "end_step"},
           {"hokuyo://10.0.0.1?command_timeout_ms=10", "command_timeout_ms"},
           {"hokuyo://10.0.0.1?connect_timeout_ms=40000", "connect_timeout_ms"},
           {"hokuyo://10.0.0.1?start_step=10000", "start_step"},
           {"hokuyo://10.0.0.1?speed=fast", "speed"},
       }) {
    auto o = HokuyoOptionsFromUri(Uri(uri));
    EXPECT_EQ(o.status().code(), absl::StatusCode::kInvalidArgument) << uri;
    EXPECT_NE(o.status().message().find(key), std::string::npos) << uri << ": " << o.status();
  }
}

}  // namespace
}  // namespace legd::hokuyo
