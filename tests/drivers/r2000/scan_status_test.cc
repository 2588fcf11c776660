// Which status_flags make a scan unusable, and how they read.

#include "drivers/r2000/scan_status.h"

#include "gtest/gtest.h"

namespace legd::r2000 {
namespace {

TEST(ScanStatusTest, InvalidDataUnstableRotationErrorsAndDefectMakeAScanUnusable) {
  for (uint32_t bit :
       {kInvalidData, kUnstableRotation, kDeviceError, kLensContaminationError,
        kLowTemperatureError, kHighTemperatureError, kDeviceOverloadError, kDeviceDefect}) {
    EXPECT_TRUE(StatusMakesScanUnusable(bit)) << DescribeStatus(bit);
    // Whatever else is set beside it.
    EXPECT_TRUE(StatusMakesScanUnusable(bit | kScanDataInfo | kDeviceWarning))
        << DescribeStatus(bit);
  }
}

TEST(ScanStatusTest, WarningsNewSettingsAndSkippedPacketsDoNot) {
  EXPECT_FALSE(StatusMakesScanUnusable(0));
  for (uint32_t bit :
       {kScanDataInfo, kNewSettings, kSkippedPackets, kDeviceWarning, kLensContaminationWarning,
        kLowTemperatureWarning, kHighTemperatureWarning, kDeviceOverloadWarning}) {
    EXPECT_FALSE(StatusMakesScanUnusable(bit)) << DescribeStatus(bit);
  }
  // Unnamed bits of the info and warning groups, and bits the table leaves
  // out, are not grounds either.
  for (int bit : {5, 6, 7, 13, 14, 15, 24, 29, 31}) {
    EXPECT_FALSE(StatusMakesScanUnusable(1u << bit)) << bit;
  }
  EXPECT_EQ(kWarningStatus & kUnusableStatus, 0u);
}

TEST(ScanStatusTest, FlagsReadByNameWithoutTheirSummaryBits) {
  EXPECT_EQ(DescribeStatus(0), "");
  EXPECT_EQ(DescribeStatus(kScanDataInfo | kNewSettings | kUnstableRotation),
            "new_settings,unstable_rotation");
  EXPECT_EQ(DescribeStatus(kDeviceWarning | kLensContaminationWarning | kHighTemperatureWarning),
            "lens_contamination_warning,high_temperature_warning");
  EXPECT_EQ(DescribeStatus(kDeviceError | kDeviceOverloadError), "device_overload_error");
  // A summary bit alone, or with only unnamed bits, is named.
  EXPECT_EQ(DescribeStatus(kDeviceError), "device_error");
  EXPECT_EQ(DescribeStatus(kDeviceError | (1u << 21)), "device_error");
  EXPECT_EQ(DescribeStatus(kDeviceDefect | kInvalidData), "invalid_data,device_defect");
}

}  // namespace
}  // namespace legd::r2000
