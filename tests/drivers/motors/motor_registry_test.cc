// The motor registry and its generic kinds: "auto" drives the simulated
// robot when the source simulates one and nothing otherwise, "sim" needs
// one, "none" drives nothing, and URIs go by their scheme.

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

TEST(MotorRegistryTest, AutoDrivesTheSimulatedRobotWhenThereIsOne) {
  const MotorRegistry r = Generic();
  auto m = r.Create("auto", WithSimulation());
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*m)->Describe(), "simulated");
  m = r.Create("auto", {});
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*m)->Describe(), "none");
}

TEST(MotorRegistryTest, SimNeedsASimulationAndNoneDrivesNothing) {
  const MotorRegistry r = Generic();
  auto m = r.Create("sim", {});
  EXPECT_EQ(m.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(m.status().message(), HasSubstr("sim://"));
  m = r.Create("sim", WithSimulation());
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*m)->Describe(), "simulated");
  m = r.Create("none", WithSimulation());
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*m)->Describe(), "none");
}

TEST(MotorRegistryTest, UrisGoByTheirSchemeAndUnknownKindsListTheKnown) {
  MotorRegistry r = Generic();
  std::string seen;
  ASSERT_TRUE(r.Register("wheels", "wheels://DEVICE", [&seen](const std::string& uri, MotorContext)
                                                          -> absl::StatusOr<std::unique_ptr<MotorInterface>> {
                 seen = uri;
                 return std::make_unique<NoMotors>();
               }).ok());
  ASSERT_TRUE(r.Create("wheels:///dev/ttyUSB0?baud=9600", {}).ok());
  EXPECT_EQ(seen, "wheels:///dev/ttyUSB0?baud=9600");
  EXPECT_EQ(r.Register("none", "none", nullptr).code(), absl::StatusCode::kAlreadyExists);
  const absl::Status s = r.Create("tank://x", {}).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("auto, none, sim, wheels://DEVICE"));
}

}  // namespace
}  // namespace legd::motors
