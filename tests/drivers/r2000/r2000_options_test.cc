#include "drivers/r2000/r2000_options.h"

#include "drivers/r2000/emulator/emulator_faults_flag.h"
#include "gtest/gtest.h"

namespace legd::r2000 {
namespace {

absl::StatusOr<R2000Options> FromUri(const std::string& uri) {
  auto parsed = ParseSourceUri(uri);
  if (!parsed.ok()) return parsed.status();
  return R2000OptionsFromUri(*parsed);
}

TEST(R2000OptionsTest, DefaultsAndEveryKey) {
  auto o = FromUri("r2000://10.0.10.9");
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->host, "10.0.10.9");
  EXPECT_EQ(o->http_port, 80);
  EXPECT_EQ(o->transport, Transport::kTcp);
  EXPECT_EQ(o->packet_type, PacketType::kC);
  o = FromUri(
      "r2000://"
      "127.0.0.1:8080?transport=udp&packet_type=B&scan_frequency_hz=50&samples_per_scan=5040"
      "&watchdog_timeout_ms=2000&data_timeout_ms=500&publish_incomplete=true");
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->http_port, 8080);
  EXPECT_EQ(o->transport, Transport::kUdp);
  EXPECT_EQ(o->packet_type, PacketType::kB);
  EXPECT_EQ(o->scan_frequency_hz, 50);
  EXPECT_EQ(o->samples_per_scan, 5040);
  EXPECT_EQ(o->watchdog_timeout_ms, 2000);
  EXPECT_EQ(o->data_timeout, absl::Milliseconds(500));
  EXPECT_TRUE(o->publish_incomplete);
}

TEST(R2000OptionsTest, BadValuesNameTheKey) {
  const struct {
    const char* uri;
    const char* says;
  } cases[] = {
      {"r2000://", "needs a host"},
      {"r2000://h:0", "port 0"},
      {"r2000://h:99999", "r2000://h:99999"},
      {"r2000://h?transport=serial", "transport"},
      {"r2000://h?packet_type=D", "packet_type"},
      {"r2000://h?scan_frequency_hz=5", "scan_frequency_hz"},
      {"r2000://h?samples_per_scan=1000", "samples_per_scan"},
      {"r2000://h?scan_frequency_hz=50&samples_per_scan=25200", "sampling_rate_max"},
      {"r2000://h?watchdog_timeout_ms=10", "watchdog_timeout_ms"},
      {"r2000://h?speed=3", "speed"},
  };
  for (const auto& c : cases) {
    const auto o = FromUri(c.uri);
    ASSERT_FALSE(o.ok()) << c.uri;
    EXPECT_EQ(o.status().code(), absl::StatusCode::kInvalidArgument) << c.uri;
    EXPECT_NE(o.status().message().find(c.says), std::string::npos) << c.uri << ": " << o.status();
  }
}

TEST(EmulatorFaultsFlagTest, ParsesAndRefuses) {
  auto f = ParseEmulatorFaults(
      "split_writes,garbage=0.2,udp_drop=0.1,udp_reorder=0.3,v100,stall,ignore_feeds,unreachable");
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_TRUE(f->split_writes && f->v100_header && f->stall && f->ignore_watchdog_feeds &&
              f->unreachable);
  EXPECT_DOUBLE_EQ(f->garbage_probability, 0.2);
  EXPECT_DOUBLE_EQ(f->udp_drop_probability, 0.1);
  EXPECT_DOUBLE_EQ(f->udp_reorder_probability, 0.3);
  EXPECT_TRUE(ParseEmulatorFaults("").ok());
  EXPECT_TRUE(ParseEmulatorFaults("none").ok());
  EXPECT_FALSE(ParseEmulatorFaults("garbage=2").ok());
  EXPECT_FALSE(ParseEmulatorFaults("garbage").ok());
  EXPECT_FALSE(ParseEmulatorFaults("gremlins").ok());
}

}  // namespace
}  // namespace legd::r2000
