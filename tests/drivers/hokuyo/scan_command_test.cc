// MD/ME requests as the driver sends them and the emulator reads them (§C3).

#include "drivers/hokuyo/scan_command.h"

#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

TEST(ScanCommandTest, TextAndParse) {
  ScanCommand c;
  EXPECT_EQ(c.Text(), "MD0000108001000");
  EXPECT_EQ(c.EchoPrefix(), "MD00001080010");
  std::string status;
  auto p = ParseScanCommand("ME0044072502300;tag", &status);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_TRUE(p->command.intensities);
  EXPECT_EQ(p->command.start_step, 44);
  EXPECT_EQ(p->command.end_step, 725);
  EXPECT_EQ(p->command.cluster, 2);
  EXPECT_EQ(p->command.interval, 3);
  EXPECT_EQ(p->command.scans, 0);
  EXPECT_EQ(p->tag, "tag");
  EXPECT_FALSE(ParseScanCommand("MD00x0108001000", &status).ok());
  EXPECT_EQ(status, "01");
  EXPECT_FALSE(ParseScanCommand("MD1080000001000", &status).ok());
  EXPECT_EQ(status, "05");
  EXPECT_FALSE(ParseScanCommand("MD00001080", &status).ok());
  EXPECT_EQ(status, "0C");
}

TEST(ScanCommandTest, ValuesRoundUpOverTheCluster) {
  ScanCommand c;
  EXPECT_EQ(c.values(), 1081u);
  c.cluster = 0;  // the same as 1
  EXPECT_EQ(c.values(), 1081u);
  c.cluster = 2;
  EXPECT_EQ(c.values(), 541u);
  c.start_step = 10;
  c.end_step = 9;
  EXPECT_EQ(c.values(), 0u);
}

}  // namespace
}  // namespace legd::hokuyo
