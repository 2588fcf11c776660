#include "drivers/r2000/emulator/parameter_store.h"

#include "drivers/r2000/pfsdp_reply.h"
#include "gtest/gtest.h"

namespace legd::r2000 {
namespace {

TEST(ParameterStoreTest, GetsValuesAndSkipsTheTrailingSeparator) {
  ParameterStore p;
  nlohmann::json reply;
  const auto r = p.Get({"scan_frequency", "samples_per_scan", "vendor", ""}, &reply);
  EXPECT_EQ(r.error_code, 0);
  EXPECT_EQ(reply["scan_frequency"], 35);
  EXPECT_EQ(reply["samples_per_scan"], 3600);
  EXPECT_EQ(reply["vendor"], "Pepperl+Fuchs");
  EXPECT_EQ(p.Get({"warp_factor"}, &reply).error_code, kPfsdpUnknownParameter);
}

TEST(ParameterStoreTest, RefusesWithTheDevicesErrorCodes) {
  ParameterStore p;
  EXPECT_EQ(p.Set({{"nope", "1"}}).error_code, kPfsdpUnknownParameter);
  EXPECT_EQ(p.Set({{"angular_fov", "180"}}).error_code, kPfsdpReadOnly);
  EXPECT_EQ(p.Set({{"scan_frequency", "fast"}}).error_code, kPfsdpInvalidValue);
  EXPECT_EQ(p.Set({{"scan_frequency", "51"}}).error_code, kPfsdpOutOfRange);
  EXPECT_EQ(p.Set({{"samples_per_scan", "3601"}}).error_code, kPfsdpOutOfRange);
  EXPECT_EQ(p.Set({{"scan_direction", "up"}}).error_code, kPfsdpInvalidValue);
  EXPECT_EQ(p.Set({}).error_code, kPfsdpArgumentMissing);
  // 50 Hz x 25200 = 1.26 MHz is past the 252 kHz sampling rate.
  EXPECT_EQ(p.Set({{"scan_frequency", "50"}, {"samples_per_scan", "25200"}}).error_code,
            kPfsdpOutOfRange);
  EXPECT_EQ(p.scan_frequency_hz(), 35);
  EXPECT_EQ(p.samples_per_scan(), 3600);
}

TEST(ParameterStoreTest, SetIsAllOrNothing) {
  ParameterStore p;
  EXPECT_EQ(p.Set({{"scan_frequency", "20"}, {"angular_fov", "1"}}).error_code, kPfsdpReadOnly);
  EXPECT_EQ(p.scan_frequency_hz(), 35);
  EXPECT_EQ(
      p.Set({{"scan_frequency", "50"}, {"samples_per_scan", "5040"}, {"scan_direction", "cw"}})
          .error_code,
      0);
  EXPECT_EQ(p.scan_frequency_hz(), 50);
  EXPECT_EQ(p.samples_per_scan(), 5040);
  EXPECT_TRUE(p.clockwise());
}

}  // namespace
}  // namespace legd::r2000
