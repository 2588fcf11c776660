// Driver options: ports per dialect, password hashes per level, and range
// checks that NaN fails.

#include "drivers/sick/sick_options.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"

namespace legd::sick {
namespace {

SickOptions Valid() {
  SickOptions o;
  o.host = "192.168.0.1";
  return o;
}

TEST(SickOptionsTest, DefaultsAreValidAndPortsFollowTheDialect) {
  SickOptions o = Valid();
  EXPECT_TRUE(ValidateSickOptions(o).ok());
  EXPECT_EQ(EffectivePort(o), 2112);
  o.dialect = Dialect::kColaA;
  EXPECT_EQ(EffectivePort(o), 2111);
  o.port = 2112;  // a TiM answers CoLa-A on 2112 too
  EXPECT_EQ(EffectivePort(o), 2112);
  EXPECT_EQ(EffectivePasswordHash(o), 0xF4724744u);
}

TEST(SickOptionsTest, OutOfRangeAndNanFail) {
  const auto fails = [](void (*set)(SickOptions*), const char* field) {
    SickOptions o = Valid();
    set(&o);
    const absl::Status s = ValidateSickOptions(o);
    EXPECT_TRUE(absl::IsInvalidArgument(s)) << field;
    EXPECT_NE(s.message().find(field), std::string::npos) << s;
  };
  fails([](SickOptions* o) { o->range_min_m = std::nan(""); }, "range_min_m");
  fails([](SickOptions* o) { o->range_max_m = std::nan(""); }, "range_max_m");
  fails([](SickOptions* o) { o->range_max_m = 0.01; }, "range_max_m");
  fails([](SickOptions* o) { o->data_timeout = absl::InfiniteDuration(); }, "data_timeout");
  fails([](SickOptions* o) { o->data_timeout = absl::Milliseconds(1); }, "data_timeout");
  fails([](SickOptions* o) { o->answer_timeout = absl::ZeroDuration(); }, "answer_timeout");
  fails([](SickOptions* o) { o->backoff_max = absl::Milliseconds(1); }, "backoff_max");
  fails([](SickOptions* o) { o->login_level = 7; }, "login_level");
  fails([](SickOptions* o) { o->login_level = 2; }, "password_hash");
  fails([](SickOptions* o) { o->host.clear(); }, "host");
  SickOptions o = Valid();
  o.login_level = 2;
  o.password_hash = 0x12345678;
  EXPECT_TRUE(ValidateSickOptions(o).ok());
  o.login_level = 0;
  EXPECT_TRUE(ValidateSickOptions(o).ok());
}

SourceUri Uri(const std::string& text) {
  auto u = ParseSourceUri(text);
  EXPECT_TRUE(u.ok()) << u.status();
  return *u;
}

TEST(SickOptionsTest, TheUriParsesIntoOptions) {
  auto o = SickOptionsFromUri(Uri("sick://192.168.0.1"));
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->host, "192.168.0.1");
  EXPECT_EQ(EffectivePort(*o), 2112);
  EXPECT_EQ(o->dialect, Dialect::kColaB);
  o = SickOptionsFromUri(
      Uri("sick://[fe80::1]:2111?dialect=a&login_level=0&start_measurement=false&"
          "data_timeout_ms=500&range_max_m=8"));
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->host, "fe80::1");
  EXPECT_EQ(o->port, 2111);
  EXPECT_EQ(o->dialect, Dialect::kColaA);
  EXPECT_EQ(o->login_level, 0);
  EXPECT_FALSE(o->start_measurement);
  EXPECT_EQ(o->data_timeout, absl::Milliseconds(500));
  EXPECT_EQ(o->range_max_m, 8);
}

TEST(SickOptionsTest, BadUrisNameTheirKey) {
  for (const auto& [uri, key] : std::vector<std::pair<std::string, std::string>>{
           {"sick://10.0.0.1:0", "port 0"},
           {"sick://10.0.0.1:99999", "port"},
           {"sick://10.0.0.1?dialect=c", "dialect"},
           {"sick://10.0.0.1?login_level=9", "login_level"},
           {"sick://10.0.0.1?data_timeout_ms=20", "data_timeout_ms"},
           {"sick://10.0.0.1?login_level=2", "login_level"},
           {"sick://10.0.0.1?range_min_m=5&range_max_m=2", "range_max_m"},
           {"sick://10.0.0.1?colour=red", "colour"},
       }) {
    auto o = SickOptionsFromUri(Uri(uri));
    EXPECT_EQ(o.status().code(), absl::StatusCode::kInvalidArgument) << uri;
    EXPECT_NE(o.status().message().find(key), std::string::npos) << uri << ": " << o.status();
  }
}

}  // namespace
}  // namespace legd::sick
