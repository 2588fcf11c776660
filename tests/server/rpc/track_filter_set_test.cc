#include "server/rpc/track_filter_set.h"

#include <memory>
#include <vector>

#include "gtest/gtest.h"
#include "proto/status_details.h"

namespace legd::rpc {
namespace {

TrackFilter Within(int range_cm) {
  TrackFilter f;
  f.max_range_cm = range_cm;
  return f;
}

TEST(TrackFilterSetTest, OneVariantPerDistinctFilterSharedByItsStreams) {
  TrackFilterSet set(4);
  auto a = set.Acquire(Within(100));
  auto b = set.Acquire(Within(100));
  auto c = set.Acquire(Within(200));
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->variant, b->variant);
  EXPECT_NE(a->variant, c->variant);
  EXPECT_GE(a->variant, TrackFilterSet::kFirstVariant);
  EXPECT_GE(c->variant, TrackFilterSet::kFirstVariant);
  EXPECT_EQ(set.size(), 2u);
  ASSERT_TRUE(set.Find(c->variant).has_value());
  EXPECT_EQ(set.Find(c->variant)->max_range_cm, 200);
  EXPECT_FALSE(set.Find(TrackFilterSet::kFirstVariant + 3).has_value()) << "never used";
  EXPECT_FALSE(set.Find(0).has_value()) << "below the numbered variants";
}

TEST(TrackFilterSetTest, AVariantIsFreedWithItsLastLeaseAndReused) {
  TrackFilterSet set(4);
  auto a = set.Acquire(Within(100));
  auto b = set.Acquire(Within(100));
  ASSERT_TRUE(a.ok() && b.ok());
  const int v = a->variant;
  a->hold.reset();
  EXPECT_TRUE(set.Find(v).has_value()) << "one stream still holds it";
  b->hold.reset();
  EXPECT_FALSE(set.Find(v).has_value());
  EXPECT_EQ(set.size(), 0u);
  auto c = set.Acquire(Within(300));
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->variant, v) << "the freed slot is taken again, so the variants stay few";
  EXPECT_EQ(set.Find(v)->max_range_cm, 300);
}

TEST(TrackFilterSetTest, RefusesBeyondItsCapacityWithAReason) {
  TrackFilterSet set(3);
  std::vector<TrackFilterSet::Lease> held;
  for (int i = 1; i <= 3; ++i) {
    auto l = set.Acquire(Within(i * 100));
    ASSERT_TRUE(l.ok()) << l.status();
    held.push_back(*l);
  }
  auto refused = set.Acquire(Within(400));
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(ReasonOf(refused.status()), kReasonTooManyFilters);
  // A filter already in use is still served, and one freed makes room.
  EXPECT_TRUE(set.Acquire(Within(200)).ok());
  held[0].hold.reset();
  EXPECT_TRUE(set.Acquire(Within(400)).ok());
}

TEST(TrackFilterSetTest, ALeaseMayOutliveTheSet) {
  std::shared_ptr<const void> hold;
  {
    TrackFilterSet set(1);
    auto l = set.Acquire(Within(100));
    ASSERT_TRUE(l.ok());
    hold = l->hold;
  }
  hold.reset();  // must not touch freed memory (ASan would say)
  SUCCEED();
}

}  // namespace
}  // namespace legd::rpc
