// The motor registry and its generic kinds: "auto" drives the simulated
// robot when the source simulates one and nothing otherwise, "sim" needs
// one, "none" drives nothing; URIs go by their scheme into typed options.

#include "drivers/motors/motor_registry.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::motors {
namespace {

using ::testing::HasSubstr;

class Simulated final : public MotorInterface {
 public:
  absl::Status SetWheelSpeeds(double, double) override { return absl::OkStatus(); }
  std::string Describe() const override { return "simulated"; }
};

MotorContext WithSimulation() {
  MotorContext c;
  c.simulated = std::make_unique<Simulated>();
  return c;
}

MotorRegistry Generic() {
  MotorRegistry r;
  EXPECT_TRUE(RegisterGenericMotors(&r).ok());
  return r;
}

// The driver a word or URI makes, through its typed options.
absl::StatusOr<std::unique_ptr<MotorInterface>> Make(const MotorRegistry& r, const std::string& uri,
                                                     MotorContext context) {
  v1::MotorsConfig c;
  if (absl::Status s = r.ParseUri(uri, &c); !s.ok()) return s;
  return r.Create(c, std::move(context));
}

TEST(MotorRegistryTest, AutoDrivesTheSimulatedRobotWhenThereIsOne) {
  const MotorRegistry r = Generic();
  v1::MotorsConfig c;
  ASSERT_TRUE(r.ParseUri("auto", &c).ok());
  EXPECT_TRUE(c.has_automatic());
  auto m = r.Create(c, WithSimulation());
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*m)->Describe(), "simulated");
  m = r.Create(c, {});
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*m)->Describe(), "none");
}

TEST(MotorRegistryTest, SimNeedsASimulationAndNoneDrivesNothing) {
  const MotorRegistry r = Generic();
  auto m = Make(r, "sim", {});
  EXPECT_EQ(m.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(m.status().message(), HasSubstr("sim://"));
  m = Make(r, "sim", WithSimulation());
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*m)->Describe(), "simulated");
  m = Make(r, "none", WithSimulation());
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*m)->Describe(), "none");
  EXPECT_EQ(Make(r, "none://x", {}).status().code(), absl::StatusCode::kInvalidArgument)
      << "a word takes nothing";
}

TEST(MotorRegistryTest, UrisGoByTheirSchemeAndUnknownKindsListTheKnown) {
  MotorRegistry r = Generic();
  std::string seen;
  MotorKind wheels;
  wheels.name = "wheels";
  wheels.form = "wheels://DEVICE";
  wheels.config_case = v1::MotorsConfig::kRoboclaw;  // borrows the RoboClaw's options
  wheels.parse = [&seen](const std::string& uri, v1::MotorsConfig* c) {
    seen = uri;
    c->mutable_roboclaw()->set_device("/dev/wheels");
    return absl::OkStatus();
  };
  wheels.create = [](const v1::MotorsConfig& c,
                     MotorContext) -> absl::StatusOr<std::unique_ptr<MotorInterface>> {
    EXPECT_EQ(c.roboclaw().device(), "/dev/wheels");
    return std::make_unique<NoMotors>();
  };
  ASSERT_TRUE(r.Register(wheels).ok());
  ASSERT_TRUE(Make(r, "wheels:///dev/ttyUSB0?baud=9600", {}).ok());
  EXPECT_EQ(seen, "wheels:///dev/ttyUSB0?baud=9600");
  EXPECT_EQ(r.Register(wheels).code(), absl::StatusCode::kAlreadyExists);
  const absl::Status s = Make(r, "tank://x", {}).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("auto, none, sim, wheels://DEVICE"));
  EXPECT_EQ(r.Create(v1::MotorsConfig(), {}).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace legd::motors
