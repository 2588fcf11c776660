#include "server/rpc/track_filter.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd::rpc {
namespace {

TEST(TrackFilterTest, LengthsAreWholeCentimetres) {
  v1::StreamTracksRequest r;
  r.set_frame(v1::FRAME_BASE);
  r.set_confirmed_only(true);
  r.set_max_range_m(2.504);
  r.mutable_region()->set_x_min_m(-0.996);
  r.mutable_region()->set_x_max_m(3.0);
  r.mutable_region()->set_y_min_m(-1.234);
  r.mutable_region()->set_y_max_m(0.005);
  const TrackFilter f = TrackFilter::Of(r);
  EXPECT_EQ(f.frame, v1::FRAME_BASE);
  EXPECT_TRUE(f.confirmed_only);
  EXPECT_EQ(f.max_range_cm, 250);
  ASSERT_TRUE(f.region.has_value());
  EXPECT_EQ(f.region->x_min_cm, -100);
  EXPECT_EQ(f.region->x_max_cm, 300);
  EXPECT_EQ(f.region->y_min_cm, -123);
  EXPECT_EQ(f.region->y_max_cm, 1);
  EXPECT_TRUE(f.by_place());
  // Below a centimetre, two requests are one filter.
  r.set_max_range_m(2.496);
  EXPECT_EQ(TrackFilter::Of(r), f);
  r.set_max_range_m(2.51);
  EXPECT_FALSE(TrackFilter::Of(r) == f);
}

TEST(TrackFilterTest, AnUnsetFrameIsTheSensorsAndOneFilterWithIt) {
  v1::StreamTracksRequest unset, sensor;
  unset.set_max_range_m(3);
  sensor.set_max_range_m(3);
  sensor.set_frame(v1::FRAME_SENSOR);
  EXPECT_EQ(TrackFilter::Of(unset).frame, v1::FRAME_SENSOR);
  EXPECT_EQ(TrackFilter::Of(unset), TrackFilter::Of(sensor));
}

TEST(TrackFilterTest, LengthsAreClampedToTheCheckedBounds) {
  EXPECT_EQ(FilterCentimetres(2000), 100000);
  EXPECT_EQ(FilterCentimetres(-2000), -100000);
  EXPECT_EQ(FilterCentimetres(std::nan("")), 0);
  EXPECT_EQ(FilterCentimetres(0.004), 0);
  EXPECT_EQ(FilterCentimetres(0.006), 1);
}

TEST(TrackFilterTest, ATinyRangeIsOneCentimetreNotOff) {
  v1::GetTracksRequest r;
  r.set_max_range_m(0.001);
  EXPECT_EQ(TrackFilter::Of(r).max_range_cm, 1);
  r.set_max_range_m(0);
  EXPECT_EQ(TrackFilter::Of(r).max_range_cm, 0);
  EXPECT_FALSE(TrackFilter::Of(r).by_place());
  EXPECT_FALSE(TrackFilter::Of(r).region.has_value());
}

TEST(TrackFilterTest, KeepsByStateRangeAndRegionInclusively) {
  TrackFilter f;
  EXPECT_TRUE(f.Keeps(/*occluded=*/true, 500, 400, -300)) << "no filter keeps everyone";
  f.confirmed_only = true;
  EXPECT_FALSE(f.Keeps(true, 1, 1, 0));
  EXPECT_TRUE(f.Keeps(false, 1, 1, 0));
  f.max_range_cm = 200;
  EXPECT_TRUE(f.Keeps(false, 2.0, 2, 0)) << "the range is inclusive";
  EXPECT_FALSE(f.Keeps(false, 2.01, 2.01, 0));
  EXPECT_FALSE(f.Keeps(false, std::nan(""), 0, 0));
  f.max_range_cm = 0;
  f.region = TrackFilter::Box{0, 300, -100, 100};
  EXPECT_TRUE(f.Keeps(false, 1, 0, 0)) << "on the edge is inside";
  EXPECT_TRUE(f.Keeps(false, 1, 3, 1));
  EXPECT_TRUE(f.Keeps(false, 1, 1.5, -1));
  EXPECT_FALSE(f.Keeps(false, 1, -0.01, 0)) << "behind";
  EXPECT_FALSE(f.Keeps(false, 1, 3.01, 0)) << "beyond";
  EXPECT_FALSE(f.Keeps(false, 1, 1, 1.01)) << "to the left";
  EXPECT_FALSE(f.Keeps(false, 1, 1, -1.01)) << "to the right";
}

}  // namespace
}  // namespace legd::rpc
