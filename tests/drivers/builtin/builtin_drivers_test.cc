// The shipped kinds are all registered, each once, and each refuses a bad
// URI of its own with a message naming the problem before anything starts.

#include "drivers/builtin/builtin_drivers.h"

#include "base/metrics.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd {
namespace {

using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

TEST(BuiltinDriversTest, EverySourceKindIsRegistered) {
  SourceRegistry r;
  ASSERT_TRUE(RegisterBuiltinSources(&r).ok());
  EXPECT_THAT(r.Forms(), UnorderedElementsAre("bag://PATH[?topic=/scan&rate=1.0]", "capture://FILE[?loop=true&rate=1.0]",
                                              "hokuyo://HOST[:PORT][?...]", "ingest://[NAME]", "r2000://HOST[:PORT][?...]",
                                              "sick://HOST[:PORT][?...]", "sim://SCENARIO[?seed=N]"));
  // Registering twice would be a programming error, and says so.
  EXPECT_EQ(RegisterBuiltinSources(&r).code(), absl::StatusCode::kAlreadyExists);
}

TEST(BuiltinDriversTest, EveryMotorKindIsRegistered) {
  motors::MotorRegistry r;
  ASSERT_TRUE(RegisterBuiltinMotors(&r).ok());
  EXPECT_THAT(r.Forms(), UnorderedElementsAre("auto", "none", "sim", "roboclaw://DEVICE?..."));
}

TEST(BuiltinDriversTest, EachKindChecksItsOwnUri) {
  SourceRegistry r;
  ASSERT_TRUE(RegisterBuiltinSources(&r).ok());
  auto metrics = metrics::CreateNullRegistry();
  RealClock clock;
  const struct {
    const char* uri;
    absl::StatusCode code;
    const char* says;
  } cases[] = {
      {"r2000://10.0.0.2?scan_frequency_hz=99", absl::StatusCode::kInvalidArgument, "scan_frequency_hz"},
      {"sick://10.0.0.3?dialect=z", absl::StatusCode::kInvalidArgument, "dialect"},
      {"hokuyo://10.0.0.4?cluster=0", absl::StatusCode::kInvalidArgument, "cluster"},
      {"bag:///no/such.bag", absl::StatusCode::kNotFound, "/no/such.bag"},
      {"capture:///no/such.txt", absl::StatusCode::kNotFound, "/no/such.txt"},
      {"sim://atlantis", absl::StatusCode::kNotFound, "atlantis"},
  };
  for (const auto& c : cases) {
    auto uri = ParseSourceUri(c.uri);
    ASSERT_TRUE(uri.ok()) << c.uri;
    SourceContext context;
    context.clock = &clock;
    context.metrics = metrics.get();
    const absl::Status s = r.Create(*uri, context).status();
    EXPECT_EQ(s.code(), c.code) << c.uri << ": " << s;
    EXPECT_THAT(s.message(), HasSubstr(c.says)) << c.uri;
  }
}

TEST(BuiltinDriversTest, TheSimulationRefusesAMountedSensor) {
  SourceRegistry r;
  ASSERT_TRUE(RegisterBuiltinSources(&r).ok());
  auto metrics = metrics::CreateNullRegistry();
  RealClock clock;
  SourceContext context;
  context.clock = &clock;
  context.metrics = metrics.get();
  context.sensor_on_base = Rigid2{0.2, 0, 0};
  const absl::Status s = r.Create(*ParseSourceUri("sim://crossing"), context).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("base origin"));
}

}  // namespace
}  // namespace legd
