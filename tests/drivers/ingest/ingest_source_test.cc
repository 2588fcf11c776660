// The ingest source: one feed at a time, frames numbered across feeds,
// states that say who feeds, and nothing after Stop.

#include "drivers/ingest/ingest_source.h"

#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::ingest {
namespace {

using ::testing::HasSubstr;

ScanFrame At(int seconds) {
  ScanFrame f;
  f.scan.acquisition_time = absl::FromUnixSeconds(1'700'000'000 + seconds);
  return f;
}

struct Recorder {
  std::vector<size_t> indices;
  v1::ComponentState state = v1::COMPONENT_STATE_UNSPECIFIED;
  std::string detail;
  source::SourceContext Context() {
    source::SourceContext c;
    c.on_frame = [this](const ScanFrame&, size_t k) { indices.push_back(k); };
    c.on_state = [this](v1::ComponentState s, const std::string& d) {
      state = s;
      detail = d;
    };
    return c;
  }
};

TEST(IngestSourceTest, OneFeedAtATime) {
  Recorder r;
  IngestSource source("front", r.Context());
  source.Start();
  EXPECT_EQ(r.state, v1::COMPONENT_STATE_STARTING);
  EXPECT_THAT(r.detail, HasSubstr("ingest://front: waiting"));
  auto first = source.Open("ipv4:127.0.0.1:5000");
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(r.state, v1::COMPONENT_STATE_RUNNING);
  EXPECT_THAT(r.detail, HasSubstr("fed by ipv4:127.0.0.1:5000"));
  auto second = source.Open("ipv4:127.0.0.1:6000");
  EXPECT_EQ(second.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(second.status().message(), HasSubstr("fed by ipv4:127.0.0.1:5000 already"));

  ASSERT_TRUE((*first)->Publish(At(1)).ok());
  ASSERT_TRUE((*first)->Publish(At(2)).ok());
  first->reset();  // the client went away
  EXPECT_EQ(r.state, v1::COMPONENT_STATE_DEGRADED);
  EXPECT_THAT(r.detail, HasSubstr("stopped feeding after 2 scans"));

  // The next client continues the numbering.
  auto third = source.Open("ipv4:127.0.0.1:6000");
  ASSERT_TRUE(third.ok()) << third.status();
  // Its scans may not run back behind the last one processed.
  const absl::Status back = (*third)->Publish(At(2));
  EXPECT_EQ(back.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(back.message(), HasSubstr("scan.acquisition_time"));
  ASSERT_TRUE((*third)->Publish(At(3)).ok());
  EXPECT_THAT(r.indices, ::testing::ElementsAre(0, 1, 2));
}

TEST(IngestSourceTest, NothingAfterStop) {
  Recorder r;
  IngestSource source("ingest", r.Context());
  source.Start();
  auto feed = source.Open("a");
  ASSERT_TRUE(feed.ok());
  source.Stop();
  EXPECT_EQ(r.state, v1::COMPONENT_STATE_STOPPED);
  EXPECT_EQ((*feed)->Publish(At(1)).code(), absl::StatusCode::kUnavailable);
  EXPECT_TRUE(r.indices.empty());
  feed->reset();
  EXPECT_EQ(r.state, v1::COMPONENT_STATE_STOPPED) << "a feed closing after Stop changes nothing";
  EXPECT_EQ(source.Open("b").status().code(), absl::StatusCode::kUnavailable);
}

}  // namespace
}  // namespace legd::ingest
