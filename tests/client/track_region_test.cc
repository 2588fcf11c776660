#include "client/track_region.h"

#include "gtest/gtest.h"

namespace legd::client {
namespace {

TEST(TrackRegionTest, ParsesFourBoundsInOrder) {
  auto r = ParseTrackRegion("0,3.5,-1,1.25");
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_DOUBLE_EQ(r->x_min_m(), 0);
  EXPECT_DOUBLE_EQ(r->x_max_m(), 3.5);
  EXPECT_DOUBLE_EQ(r->y_min_m(), -1);
  EXPECT_DOUBLE_EQ(r->y_max_m(), 1.25);
}

TEST(TrackRegionTest, RefusesWhatIsNotFourNumbers) {
  for (const char* bad :
       {"", "1,2,3", "1,2,3,4,5", "0,x,0,1", "0,inf,0,1", "0,nan,0,1", "0,,0,1"}) {
    auto r = ParseTrackRegion(bad);
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(r.status().message().find("XMIN,XMAX,YMIN,YMAX"), absl::string_view::npos) << bad;
  }
}

}  // namespace
}  // namespace legd::client
