// A URI's parameters onto a typed options message: each type parsed, enums
// by their short names, and every wrong key or value named.

#include "proto/uri_fields.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "legd/v1/sources.pb.h"

namespace legd {
namespace {

using ::testing::HasSubstr;

TEST(UriFieldsTest, EveryTypeAndEnumsByTheirShortNames) {
  v1::HokuyoSourceConfig h;
  ASSERT_TRUE(SetFieldsFromUriParams(
                  "hokuyo", {{"intensities", "true"}, {"start_step", "-1"}, {"cluster", "3"}},
                  {"host", "port"}, &h)
                  .ok());
  EXPECT_TRUE(h.intensities());
  EXPECT_EQ(h.start_step(), -1);
  EXPECT_EQ(h.cluster(), 3u);
  v1::SickSourceConfig s;
  ASSERT_TRUE(
      SetFieldsFromUriParams("sick", {{"dialect", "a"}, {"range_max_m", "8.5"}}, {}, &s).ok());
  EXPECT_EQ(s.dialect(), v1::SICK_DIALECT_COLA_A);
  EXPECT_EQ(s.range_max_m(), 8.5);
  ASSERT_TRUE(SetFieldsFromUriParams("sick", {{"dialect", "COLA_B"}}, {}, &s).ok());
  EXPECT_EQ(s.dialect(), v1::SICK_DIALECT_COLA_B);
  ASSERT_TRUE(SetFieldsFromUriParams("sick", {{"dialect", "SICK_DIALECT_COLA_A"}}, {}, &s).ok());
  EXPECT_EQ(s.dialect(), v1::SICK_DIALECT_COLA_A);
  v1::R2000SourceConfig r;
  ASSERT_TRUE(
      SetFieldsFromUriParams("r2000", {{"transport", "udp"}, {"packet_type", "B"}}, {}, &r).ok());
  EXPECT_EQ(r.transport(), v1::R2000_TRANSPORT_UDP);
  EXPECT_EQ(r.packet_type(), v1::R2000_PACKET_TYPE_B);
  v1::BagSourceConfig b;
  ASSERT_TRUE(SetFieldsFromUriParams("bag", {{"topic", "/scan_front"}}, {"path"}, &b).ok());
  EXPECT_EQ(b.topic(), "/scan_front");
}

TEST(UriFieldsTest, WrongKeysAndValuesAreNamed) {
  const struct {
    std::map<std::string, std::string> params;
    const char* says;
  } cases[] = {
      {{{"colour", "red"}}, "unknown parameter 'colour' (want dialect, login_level"},
      {{{"host", "10.0.0.1"}}, "unknown parameter 'host'"},  // the URI's path sets it
      {{{"login_level", "-3"}}, "login_level=-3 must be an integer >= 0"},
      {{{"login_level", "3.5"}}, "login_level=3.5 must be an integer"},
      {{{"start_measurement", "yes"}}, "start_measurement=yes must be true or false"},
      {{{"range_min_m", "nan"}}, "range_min_m=nan must be a finite number"},
      {{{"dialect", "cola_c"}}, "dialect=cola_c must be one of a, b"},
      {{{"dialect", "unspecified"}}, "dialect=unspecified must be one of a, b"},
  };
  for (const auto& c : cases) {
    v1::SickSourceConfig s;
    const absl::Status st = SetFieldsFromUriParams("sick", c.params, {"host", "port"}, &s);
    EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument) << c.says;
    EXPECT_THAT(st.message(), HasSubstr(c.says));
  }
}

}  // namespace
}  // namespace legd
