// The source registry: a URI's scheme picks the kind that fills the typed
// options, the options' case picks the kind that builds the source, each
// is registered once, and an unknown scheme's error lists what there is.

#include "drivers/source/source_registry.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::source {
namespace {

using ::testing::HasSubstr;

class Named final : public ScanSourceInterface {
 public:
  explicit Named(std::string name) : name(std::move(name)) {}
  void Start() override {}
  void Stop() override {}
  const std::string name;
};

// An "ingest" kind and a "sim" kind, with the real config cases.
SourceKind Ingest(int* made) {
  return TypedSourceKind<v1::IngestSourceConfig>(
      "ingest", "ingest://[NAME]", v1::SourceConfig::kIngest, &v1::SourceConfig::mutable_ingest,
      &v1::SourceConfig::ingest,
      [](const SourceUri& uri) -> absl::StatusOr<v1::IngestSourceConfig> {
        if (uri.path == "bad") return absl::InvalidArgumentError("bad name");
        v1::IngestSourceConfig c;
        c.set_name(uri.path);
        return c;
      },
      [made](const v1::IngestSourceConfig& c,
             SourceContext) -> absl::StatusOr<std::unique_ptr<ScanSourceInterface>> {
        ++*made;
        return std::make_unique<Named>(c.name());
      });
}

SourceKind Sim(int* made) {
  return TypedSourceKind<v1::SimSourceConfig>(
      "sim", "sim://SCENARIO", v1::SourceConfig::kSim, &v1::SourceConfig::mutable_sim,
      &v1::SourceConfig::sim,
      [](const SourceUri& uri) -> absl::StatusOr<v1::SimSourceConfig> {
        v1::SimSourceConfig c;
        c.set_scenario(uri.path);
        return c;
      },
      [made](const v1::SimSourceConfig& c,
             SourceContext) -> absl::StatusOr<std::unique_ptr<ScanSourceInterface>> {
        ++*made;
        return std::make_unique<Named>(c.scenario());
      });
}

TEST(SourceRegistryTest, TheSchemeFillsTheOptionsAndTheOptionsMakeTheSource) {
  SourceRegistry r;
  int ingests = 0, sims = 0;
  ASSERT_TRUE(r.Register(Ingest(&ingests)).ok());
  ASSERT_TRUE(r.Register(Sim(&sims)).ok());
  v1::SourceConfig c;
  ASSERT_TRUE(r.ParseUri("sim://crossing", &c).ok());
  ASSERT_EQ(c.lidar_case(), v1::SourceConfig::kSim);
  EXPECT_EQ(c.sim().scenario(), "crossing");
  // Another URI replaces the kind, not adds to it.
  ASSERT_TRUE(r.ParseUri("ingest://front", &c).ok());
  ASSERT_EQ(c.lidar_case(), v1::SourceConfig::kIngest);
  auto s = r.Create(c, {});
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(static_cast<Named*>(s->get())->name, "front");
  EXPECT_EQ(ingests, 1);
  EXPECT_EQ(sims, 0);
  // The kind's own refusal comes through as it is.
  EXPECT_EQ(r.ParseUri("ingest://bad", &c).code(), absl::StatusCode::kInvalidArgument);
}

TEST(SourceRegistryTest, NoneIsNoSource) {
  SourceRegistry r;
  int made = 0;
  ASSERT_TRUE(r.Register(Sim(&made)).ok());
  v1::SourceConfig c;
  c.mutable_sim()->set_scenario("crossing");
  for (const char* none : {"none", ""}) {
    ASSERT_TRUE(r.ParseUri(none, &c).ok());
    EXPECT_EQ(c.lidar_case(), v1::SourceConfig::LIDAR_NOT_SET);
    auto s = r.Create(c, {});
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(*s, nullptr);
  }
  EXPECT_EQ(made, 0);
}

TEST(SourceRegistryTest, AKindIsRegisteredOnce) {
  SourceRegistry r;
  int made = 0;
  ASSERT_TRUE(r.Register(Sim(&made)).ok());
  EXPECT_EQ(r.Register(Sim(&made)).code(), absl::StatusCode::kAlreadyExists);
  SourceKind same_scheme = Ingest(&made);
  same_scheme.scheme = "sim";
  EXPECT_EQ(r.Register(same_scheme).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_THAT(r.Forms(), ::testing::ElementsAre("sim://SCENARIO"));
  // The refused kind left nothing behind: its case is free for the real one.
  EXPECT_TRUE(r.Register(Ingest(&made)).ok());
}

TEST(SourceRegistryTest, AnUnknownSchemeListsTheKnownForms) {
  SourceRegistry r;
  int made = 0;
  ASSERT_TRUE(r.Register(Sim(&made)).ok());
  ASSERT_TRUE(r.Register(Ingest(&made)).ok());
  v1::SourceConfig c;
  const absl::Status s = r.ParseUri("gamma://x", &c);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("'gamma://'"));
  EXPECT_THAT(s.message(), HasSubstr("ingest://[NAME], sim://SCENARIO or none"));
  // A kind in the options that nobody registered.
  c.mutable_hokuyo()->set_host("h");
  EXPECT_EQ(r.Create(c, {}).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace legd::source
