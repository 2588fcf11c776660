#include "server/rpc/grpc_server.h"

#include "client/legd_client.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "server/rpc/daemon_service.h"

namespace legd::rpc {
namespace {

using ::testing::HasSubstr;
using Serving = grpc::health::v1::HealthCheckResponse;

class FakeStatus final : public StatusProviderInterface {
 public:
  v1::GetStatusResponse GetStatus() const override {
    v1::GetStatusResponse r;
    r.set_version("9.9.9");
    r.set_uptime_s(42);
    auto* c = r.add_components();
    c->set_name("source");
    c->set_state(v1::COMPONENT_STATE_DEGRADED);
    return r;
  }
};

// Answers ReloadModel with `result`, keeping the path it was given.
class FakeModels final : public ModelControlInterface {
 public:
  absl::StatusOr<v1::ReloadModelResponse> ReloadModel(const std::string& path) override {
    asked = path;
    if (!refuse.ok()) return refuse;
    v1::ReloadModelResponse r;
    r.set_classifier("default");
    r.set_model(path.empty() ? "built-in" : path);
    return r;
  }
  std::string asked = "(none)";
  absl::Status refuse;
};

v1::ServerConfig LoopbackConfig(const std::string& address = "127.0.0.1:0") {
  v1::DaemonConfig c;
  c.mutable_server()->set_grpc_address(address);
  MaterializeDefaults(&c);
  return c.server();
}

class GrpcServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto s = GrpcServer::Start(LoopbackConfig(), {{"legd.v1.Daemon", &service_}});
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = std::move(*s);
  }
  FakeStatus status_;
  FakeModels models_;
  rpc::AuthPolicy auth_;
  rpc::StreamLimiter limiter_{8};
  RealClock clock_;
  DaemonService service_{&status_, &models_, rpc::CallEnv{&auth_, &limiter_, &clock_}};
  std::unique_ptr<GrpcServer> server_;
};

TEST_F(GrpcServerTest, BindsAFreePortAndServesGetStatusThroughTheHandler) {
  EXPECT_GT(server_->port(), 0);
  client::LegdClient client(server_->listen_address(), absl::Seconds(5));
  auto st = client.GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_EQ(st->version(), "9.9.9");
  EXPECT_EQ(st->uptime_s(), 42);
  ASSERT_EQ(st->components_size(), 1);
  EXPECT_EQ(st->components(0).state(), v1::COMPONENT_STATE_DEGRADED);
}

// The handler checks the request, hands the path on and returns what the
// daemon did, or its refusal with the code unchanged.
TEST_F(GrpcServerTest, ReloadModelHandsThePathOnAndKeepsARefusalsCode) {
  client::LegdClient client(server_->listen_address(), absl::Seconds(5));
  auto r = client.ReloadModel("/models/site.legmodel");
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(models_.asked, "/models/site.legmodel");
  EXPECT_EQ(r->model(), "/models/site.legmodel");
  models_.refuse = absl::DataLossError("site.legmodel: truncated");
  auto refused = client.ReloadModel("/models/site.legmodel");
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(refused.status().message(), HasSubstr("truncated"));
  models_.asked = "(none)";
  auto bad = client.ReloadModel(std::string("a\nb"));
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(models_.asked, "(none)") << "a refused request reaches nothing";
}

TEST_F(GrpcServerTest, HealthFollowsSetServingOverallAndPerService) {
  client::LegdClient client(server_->listen_address(), absl::Seconds(5));
  EXPECT_EQ(*client.CheckHealth(), Serving::NOT_SERVING);
  server_->SetServing(true);
  EXPECT_EQ(*client.CheckHealth(), Serving::SERVING);
  EXPECT_EQ(*client.CheckHealth("legd.v1.Daemon"), Serving::SERVING);
  auto unknown = client.CheckHealth("legd.v1.Nope");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kNotFound);
  server_->SetServing(false);
  EXPECT_EQ(*client.CheckHealth("legd.v1.Daemon"), Serving::NOT_SERVING);
}

// A service held down (the Perception service while no LiDAR data comes)
// is NOT_SERVING on its own; the server and its other services serve on,
// and it serves again once up, or goes down with the server.
TEST(GrpcServerHealthTest, AServiceHeldDownIsNotServingAlone) {
  FakeStatus status;
  rpc::AuthPolicy auth;
  rpc::StreamLimiter limiter{8};
  RealClock clock;
  FakeModels models;
  DaemonService daemon{&status, &models, rpc::CallEnv{&auth, &limiter, &clock}};
  grpc::Service other;  // no methods: health checks go by the name it is given
  auto s = GrpcServer::Start(LoopbackConfig(),
                             {{"legd.v1.Daemon", &daemon}, {"legd.v1.Perception", &other}});
  ASSERT_TRUE(s.ok()) << s.status();
  client::LegdClient client((*s)->listen_address(), absl::Seconds(5));
  (*s)->SetServiceUp("legd.v1.Perception", false);
  EXPECT_EQ(*client.CheckHealth("legd.v1.Perception"), Serving::NOT_SERVING)
      << "the server is not serving yet";
  (*s)->SetServing(true);
  EXPECT_EQ(*client.CheckHealth(), Serving::SERVING);
  EXPECT_EQ(*client.CheckHealth("legd.v1.Daemon"), Serving::SERVING);
  EXPECT_EQ(*client.CheckHealth("legd.v1.Perception"), Serving::NOT_SERVING) << "held down";
  (*s)->SetServiceUp("legd.v1.Perception", true);
  EXPECT_EQ(*client.CheckHealth("legd.v1.Perception"), Serving::SERVING);
  (*s)->SetServing(false);
  EXPECT_EQ(*client.CheckHealth("legd.v1.Perception"), Serving::NOT_SERVING);
}

TEST_F(GrpcServerTest, SecondServerOnTheSamePortIsRefused) {
  FakeStatus other_status;
  DaemonService other(&other_status, &models_, rpc::CallEnv{&auth_, &limiter_, &clock_});
  auto s =
      GrpcServer::Start(LoopbackConfig(server_->listen_address()), {{"legd.v1.Daemon", &other}});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(s.status().message(), HasSubstr(server_->listen_address()));
}

TEST_F(GrpcServerTest, ShutdownEndsServingAndIsIdempotent) {
  const std::string address = server_->listen_address();
  server_->Shutdown(absl::Milliseconds(500));
  server_->Shutdown(absl::Milliseconds(500));
  client::LegdClient client(address, absl::Seconds(1));
  EXPECT_FALSE(client.GetStatus().ok());
}

}  // namespace
}  // namespace legd::rpc
