// The shipped kinds are all registered, each once, and each refuses a bad
// URI of its own with a message naming the problem before anything starts.

#include "drivers/builtin/builtin_drivers.h"

#include "base/metrics.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/config_rules.h"

namespace legd::builtin {
namespace {

using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

TEST(BuiltinDriversTest, EverySourceKindIsRegistered) {
  source::SourceRegistry r;
  ASSERT_TRUE(RegisterBuiltinSources(&r).ok());
  EXPECT_THAT(r.Forms(),
              UnorderedElementsAre(
                  "bag://PATH[?topic=/scan&rate=1.0]", "capture://FILE[?loop=true&rate=1.0]",
                  "hokuyo://HOST[:PORT][?...]", "ingest://[NAME]",
                  "mcap://PATH.mcap[?rate=1.0&sensor=NAME]", "r2000://HOST[:PORT][?...]",
                  "sick://HOST[:PORT][?...]", "sim://SCENARIO[?seed=N]"));
  // Registering twice would be a programming error, and says so.
  EXPECT_EQ(RegisterBuiltinSources(&r).code(), absl::StatusCode::kAlreadyExists);
}

TEST(BuiltinDriversTest, EveryMotorKindIsRegistered) {
  motors::MotorRegistry r;
  ASSERT_TRUE(RegisterBuiltinMotors(&r).ok());
  EXPECT_THAT(r.Forms(), UnorderedElementsAre("auto", "none", "sim", "roboclaw://DEVICE?..."));
}

// A URI through the three checks a daemon makes: the kind's parse, the
// schema's rules, the kind's own when it builds the source.
absl::Status Through(const source::SourceRegistry& r, const std::string& uri,
                     const source::SourceContext& context) {
  v1::SourceConfig c;
  if (absl::Status s = r.ParseUri(uri, &c); !s.ok()) return s;
  if (absl::Status s = ValidateConfig(c); !s.ok()) return s;
  return r.Create(c, context).status();
}

source::SourceContext Context(const Clock* clock, metrics::Registry* metrics) {
  source::SourceContext context;
  context.clock = clock;
  context.metrics = metrics;
  return context;
}

TEST(BuiltinDriversTest, EachKindChecksItsOwnUri) {
  source::SourceRegistry r;
  ASSERT_TRUE(RegisterBuiltinSources(&r).ok());
  auto metrics = metrics::CreateNullRegistry();
  RealClock clock;
  const struct {
    const char* uri;
    absl::StatusCode code;
    const char* says;
  } cases[] = {
      {"r2000://10.0.0.2?scan_frequency_hz=99", absl::StatusCode::kInvalidArgument,
       "r2000.scan_frequency_hz"},
      {"r2000://10.0.0.2?scan_frequency_hz=50&samples_per_scan=25200",
       absl::StatusCode::kInvalidArgument, "sampling_rate_max"},
      {"sick://10.0.0.3?dialect=z", absl::StatusCode::kInvalidArgument, "dialect"},
      {"sick://10.0.0.3?login_level=2", absl::StatusCode::kInvalidArgument, "login_level"},
      {"hokuyo://10.0.0.4?cluster=0", absl::StatusCode::kInvalidArgument, "hokuyo.cluster"},
      {"hokuyo://10.0.0.4?start_step=500&end_step=400", absl::StatusCode::kInvalidArgument,
       "end_step"},
      {"ingest://front?colour=red", absl::StatusCode::kInvalidArgument, "colour"},
      {"bag:///no/such.bag", absl::StatusCode::kNotFound, "/no/such.bag"},
      {"bag:///x.bag?rate=0", absl::StatusCode::kInvalidArgument, "bag.rate"},
      {"capture:///no/such.txt", absl::StatusCode::kNotFound, "/no/such.txt"},
      {"sim://atlantis", absl::StatusCode::kNotFound, "atlantis"},
      {"sim://crossing?seed=-1", absl::StatusCode::kInvalidArgument, "seed"},
  };
  for (const auto& c : cases) {
    const absl::Status s = Through(r, c.uri, Context(&clock, metrics.get()));
    EXPECT_EQ(s.code(), c.code) << c.uri << ": " << s;
    EXPECT_THAT(s.message(), HasSubstr(c.says)) << c.uri;
  }
}

TEST(BuiltinDriversTest, EveryKindsUriFillsItsTypedOptions) {
  const struct {
    const char* uri;
    const char* text;  // of the SourceConfig, in part
  } cases[] = {
      {"sim://crossing?seed=4", "sim {\n  scenario: \"crossing\"\n  seed: 4\n}"},
      {"r2000://[fe80::1]:8080?transport=udp&packet_type=a",
       "host: \"fe80::1\"\n  http_port: 8080\n  transport: R2000_TRANSPORT_UDP\n  packet_type: "
       "R2000_PACKET_TYPE_A"},
      {"sick://lms.local?dialect=cola_a&start_measurement=false",
       "host: \"lms.local\"\n  port: 0\n  dialect: SICK_DIALECT_COLA_A\n  start_measurement: "
       "false"},
      {"hokuyo://10.0.0.4:10941?intensities=true",
       "host: \"10.0.0.4\"\n  port: 10941\n  intensities: true"},
      {"bag:///data/x.bag?topic=/scan_front&rate=2",
       "path: \"/data/x.bag\"\n  topic: \"/scan_front\"\n  rate: 2"},
      {"capture:///data/c.txt?loop=true", "path: \"/data/c.txt\"\n  loop: true"},
      {"ingest://front", "ingest {\n  name: \"front\"\n}"},
      {"ingest://", "ingest {\n}"},
  };
  source::SourceRegistry r;
  ASSERT_TRUE(RegisterBuiltinSources(&r).ok());
  for (const auto& c : cases) {
    v1::SourceConfig config;
    ASSERT_TRUE(r.ParseUri(c.uri, &config).ok()) << c.uri;
    EXPECT_THAT(config.DebugString(), HasSubstr(c.text)) << c.uri;
  }
}

}  // namespace
}  // namespace legd::builtin
