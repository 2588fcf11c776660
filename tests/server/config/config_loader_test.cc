#include "server/config/config_loader.h"

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/subprocess.h"

namespace legd::config {
namespace {

using ::testing::HasSubstr;

absl::StatusOr<v1::DaemonConfig> FromText(const std::string& text) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/c.textproto";
  {
    std::ofstream out(path);
    out << text;
  }
  auto c = BuildDaemonConfig(path, {});
  std::filesystem::remove_all(dir);
  return c;
}

TEST(ConfigLoaderTest, DefaultsWithoutAFile) {
  auto c = BuildDaemonConfig(std::nullopt, {});
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->server().grpc_address(), "127.0.0.1:50051");
  EXPECT_EQ(c->server().metrics_address(), "127.0.0.1:9464");
  EXPECT_EQ(c->logging().level(), v1::LOG_LEVEL_INFO);
  // Defaults are made explicit, so printing shows them.
  EXPECT_TRUE(c->server().has_keepalive_time_s());
  EXPECT_TRUE(c->heartbeat().has_period_s());
}

// A stand-in for the source registry's parser: "sim://NAME" only.
absl::Status ParseSimOnly(const std::string& uri, v1::SourceConfig* source) {
  source->clear_lidar();
  if (uri == "none") return absl::OkStatus();
  if (uri.rfind("sim://", 0) != 0) return absl::InvalidArgumentError("want sim://");
  source->mutable_sim()->set_scenario(uri.substr(6));
  return absl::OkStatus();
}

absl::StatusOr<v1::DaemonConfig> WithSource(const std::string& text,
                                            const DaemonConfigOverrides& o = {}) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/c.textproto";
  std::ofstream(path) << text;
  DeviceUriParsers parsers;
  parsers.source = ParseSimOnly;
  parsers.motors = [](const std::string& uri, v1::MotorsConfig* m) {
    m->clear_driver();
    if (uri == "none")
      m->mutable_none();
    else if (uri == "auto")
      m->mutable_automatic();
    else
      return absl::InvalidArgumentError("want none or auto");
    return absl::OkStatus();
  };
  auto c = BuildDaemonConfig(path, o, parsers);
  std::filesystem::remove_all(dir);
  return c;
}

TEST(ConfigLoaderTest, TheLidarUriBecomesTypedOptions) {
  auto c = WithSource("");  // the default URI
  ASSERT_TRUE(c.ok()) << c.status();
  ASSERT_TRUE(c->source().has_sim());
  EXPECT_EQ(c->source().sim().scenario(), "messy_indoor");
  EXPECT_EQ(c->source().sim().seed(), 1u) << "the typed options' defaults are made explicit";
  EXPECT_TRUE(c->source().sim().has_seed());
  EXPECT_EQ(c->source().lidar_uri(), "") << "the short form is spent";
  c = WithSource("source { lidar_uri: \"sim://crossing\" }");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->source().sim().scenario(), "crossing");
  c = WithSource("source { lidar_uri: \"bag://x\" }");
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("source.lidar_uri: want sim://"));
  // The motors likewise.
  c = WithSource("");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_TRUE(c->motors().has_automatic());
  EXPECT_EQ(c->motors().uri(), "");
  c = WithSource("motors { uri: \"none\" roboclaw { device: \"/dev/x\" } }");
  EXPECT_THAT(c.status().message(), HasSubstr("give motors.uri or one typed driver"));
  c = WithSource("motors { roboclaw { device: \"/dev/x\" address: 7 } }");
  EXPECT_THAT(c.status().message(), HasSubstr("motors.roboclaw.address"));
}

TEST(ConfigLoaderTest, ATypedSourceIsHeldToItsRulesAndTheFlagWins) {
  auto c = WithSource("source { sick { host: \"10.0.0.3\" } }");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->source().sick().data_timeout_ms(), 1000u);
  EXPECT_TRUE(c->source().sick().has_data_timeout_ms());
  EXPECT_FALSE(c->source().has_r2000()) << "only the member set is filled in";
  c = WithSource("source { sick { host: \"10.0.0.3\" data_timeout_ms: 20 } }");
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("source.sick.data_timeout_ms"));
  c = WithSource("source { lidar_uri: \"sim://crossing\" sick { host: \"10.0.0.3\" } }");
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("not both"));
  DaemonConfigOverrides o;
  o.lidar_uri = "sim://atrium";
  c = WithSource("source { sick { host: \"10.0.0.3\" } }", o);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->source().sim().scenario(), "atrium");
  o.lidar_uri = "none";
  c = WithSource("source { sick { host: \"10.0.0.3\" } }", o);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->source().lidar_case(), v1::SourceConfig::LIDAR_NOT_SET);
}

TEST(ConfigLoaderTest, FileValuesAndFlagOverrides) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/c.textproto";
  {
    std::ofstream out(path);
    out << "# comment\nserver { grpc_address: \"0.0.0.0:7000\" metrics_address: \"0.0.0.0:7001\" "
           "}\n"
           "logging { level: LOG_LEVEL_DEBUG }\n"
           "perception { classifier { model_path: \"/models/site.legmodel\" } }\n";
  }
  auto c = BuildDaemonConfig(path, {});
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->server().grpc_address(), "0.0.0.0:7000");
  EXPECT_EQ(c->logging().level(), v1::LOG_LEVEL_DEBUG);
  EXPECT_EQ(c->perception().classifier().model_path(), "/models/site.legmodel");

  DaemonConfigOverrides o;
  o.grpc_address = "127.0.0.1:0";
  o.log_level = v1::LOG_LEVEL_WARN;
  o.model_path = "/models/adapted.legmodel";  // legd --model_path
  c = BuildDaemonConfig(path, o);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->server().grpc_address(), "127.0.0.1:0");
  EXPECT_EQ(c->server().metrics_address(), "0.0.0.0:7001");
  EXPECT_EQ(c->logging().level(), v1::LOG_LEVEL_WARN);
  EXPECT_EQ(c->perception().classifier().model_path(), "/models/adapted.legmodel");
  std::filesystem::remove_all(dir);
}

// Settings that counted scans were replaced by seconds; a config that still
// sets one is refused, not silently run with the new default.
TEST(ConfigLoaderTest, TheRemovedScanCountsAreRefusedByName) {
  for (const char* old : {"min_leg_age_scans", "confirm_updates"}) {
    auto c = FromText(std::string("tracker { ") + old + ": 2 }\n");
    ASSERT_FALSE(c.ok()) << old;
    EXPECT_THAT(c.status().message(), HasSubstr(old));
  }
  auto c = FromText("tracker { min_leg_age_s: 0.1 confirm_s: 0.2 }\n");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->tracker().min_leg_age_s(), 0.1);
  EXPECT_EQ(c->tracker().confirm_s(), 0.2);
}

// The time fields took the API's one suffix, _s; the old names are refused
// with the new one.
TEST(ConfigLoaderTest, TheRenamedTimeFieldsAreRefusedNamingTheirNewNames) {
  for (const auto& [text, now] : std::vector<std::pair<std::string, std::string>>{
           {"heartbeat { period_seconds: 5 }", "period_s"},
           {"server { shutdown_deadline_seconds: 2 }", "shutdown_deadline_s"},
           {"server { keepalive_time_seconds: 20 }", "keepalive_time_s"}}) {
    auto c = FromText(text);
    ASSERT_FALSE(c.ok()) << text;
    EXPECT_THAT(c.status().message(), HasSubstr("(it is now " + now + ")")) << c.status();
  }
  auto c = FromText("heartbeat { period_s: 5 }");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->heartbeat().period_s(), 5);
}

TEST(ConfigLoaderTest, UnknownFieldNamesTheFieldAndLine) {
  auto c = FromText("server {\n  grpc_adress: \"x:1\"\n}\n");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("grpc_adress"));
  EXPECT_THAT(c.status().message(), HasSubstr(":2:"));
}

TEST(ConfigLoaderTest, UnknownTopLevelSection) {
  auto c = FromText("gearbox { }\n");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr("gearbox"));
}

TEST(ConfigLoaderTest, BadEnumValue) {
  auto c = FromText("logging { level: LOUD }\n");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr("LOUD"));
}

TEST(ConfigLoaderTest, UnspecifiedEnumRejected) {
  auto c = FromText("logging { level: LOG_LEVEL_UNSPECIFIED }\n");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr("logging.level"));
}

TEST(ConfigLoaderTest, WrongTypeAndSyntaxErrors) {
  EXPECT_FALSE(FromText("heartbeat { period_s: \"one\" }\n").ok());
  EXPECT_FALSE(FromText("heartbeat { period_s: 1 \n").ok());
  EXPECT_FALSE(FromText("server { keepalive_time_s: 1e400 }\n").ok());
}

TEST(ConfigLoaderTest, OutOfRangeValuesNameFieldAndBound) {
  struct Case {
    std::string text, field, bound;
  };
  const Case cases[] = {
      {"heartbeat { period_s: -1 }", "heartbeat.period_s", "minimum 0"},
      {"heartbeat { period_s: 4000 }", "heartbeat.period_s", "maximum 3600"},
      {"server { keepalive_time_s: 0.5 }", "server.keepalive_time_s", "minimum 1"},
      {"server { shutdown_deadline_s: 5 }", "server.shutdown_deadline_s", "maximum 2.5"},
      {"server { keepalive_timeout_s: nan }", "server.keepalive_timeout_s", "NaN"},
      {"server { keepalive_timeout_s: inf }", "server.keepalive_timeout_s", "maximum"},
  };
  for (const auto& c : cases) {
    auto r = FromText(c.text);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_THAT(r.status().message(), HasSubstr(c.field)) << c.text;
    EXPECT_THAT(r.status().message(), HasSubstr(c.bound)) << c.text;
  }
}

TEST(ConfigLoaderTest, BadAddresses) {
  for (const char* a :
       {"", "localhost", ":80", "host:", "host:99999", "host:-1", "::1:80", "[::1:80", "host:8a"}) {
    DaemonConfigOverrides o;
    o.grpc_address = a;
    auto r = BuildDaemonConfig(std::nullopt, o);
    ASSERT_FALSE(r.ok()) << a;
    EXPECT_THAT(r.status().message(), HasSubstr("server.grpc_address")) << a;
  }
  DaemonConfigOverrides ok;
  ok.grpc_address = "[::1]:0";
  EXPECT_TRUE(BuildDaemonConfig(std::nullopt, ok).ok());
}

TEST(ConfigLoaderTest, FoxgloveAddressAndOrigins) {
  DaemonConfigOverrides o;
  o.foxglove_address = "host:99999";
  auto r = BuildDaemonConfig(std::nullopt, o);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("server.foxglove_address"));
  for (const char* off : {"", "none"}) {
    o.foxglove_address = off;
    EXPECT_TRUE(BuildDaemonConfig(std::nullopt, o).ok()) << off;
  }
  v1::ServerConfig server;
  server.add_foxglove_allowed_origins("https://lichtblick.example:8080");
  EXPECT_TRUE(CheckServerSecurity(server).ok());
  // "null" is what any site's sandboxed frame sends.
  for (const char* bad : {"null", "file://", "lichtblick.example"}) {
    server.clear_foxglove_allowed_origins();
    server.add_foxglove_allowed_origins(bad);
    EXPECT_THAT(std::string(CheckServerSecurity(server).message()), HasSubstr("not a web origin"))
        << bad;
  }
}

TEST(ConfigLoaderTest, MissingFileIsNotFoundNamingThePath) {
  auto r = BuildDaemonConfig(std::string("/nonexistent/legd.textproto"), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(r.status().message(), HasSubstr("/nonexistent/legd.textproto"));
}

// Every config file the project ships must load, so a schema change that
// breaks one fails here rather than in a deployment.
TEST(ConfigLoaderTest, EveryShippedConfigParses) {
  int count = 0;
  for (const char* sub : {"deploy", "config"}) {
    const std::filesystem::path root = std::filesystem::path(testing::SourceDir()) / sub;
    if (!std::filesystem::exists(root)) continue;
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
      if (e.path().extension() != ".textproto") continue;
      ++count;
      auto c = BuildDaemonConfig(e.path().string(), {});
      EXPECT_TRUE(c.ok()) << e.path() << ": " << c.status();
    }
  }
  EXPECT_GE(count, 1) << "no shipped configs found under " << testing::SourceDir();
}

}  // namespace
}  // namespace legd::config
