// The source registry: a scheme maps to its kind, a scheme is registered
// once, and an unknown scheme's error lists what there is.

#include "drivers/source/source_registry.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd {
namespace {

using ::testing::HasSubstr;

class Named final : public ScanSourceInterface {
 public:
  explicit Named(std::string path) : path(std::move(path)) {}
  void Start() override {}
  void Stop() override {}
  const std::string path;
};

SourceRegistry::Factory Making(int* made) {
  return [made](const SourceUri& uri, SourceContext) -> absl::StatusOr<std::unique_ptr<ScanSourceInterface>> {
    ++*made;
    if (uri.path.empty()) return absl::InvalidArgumentError("needs a path");
    return std::make_unique<Named>(uri.path);
  };
}

TEST(SourceRegistryTest, TheSchemeChoosesTheKind) {
  SourceRegistry r;
  int a = 0, b = 0;
  ASSERT_TRUE(r.Register("alpha", "alpha://X", Making(&a)).ok());
  ASSERT_TRUE(r.Register("beta", "beta://Y", Making(&b)).ok());
  auto s = r.Create({"beta", "here", {}}, {});
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(static_cast<Named*>(s->get())->path, "here");
  EXPECT_EQ(a, 0);
  EXPECT_EQ(b, 1);
  // The kind's own refusal comes through as it is.
  EXPECT_EQ(r.Create({"alpha", "", {}}, {}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(a, 1);
}

TEST(SourceRegistryTest, ASchemeIsRegisteredOnce) {
  SourceRegistry r;
  int made = 0;
  ASSERT_TRUE(r.Register("alpha", "alpha://X", Making(&made)).ok());
  EXPECT_EQ(r.Register("alpha", "alpha://Z", Making(&made)).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_THAT(r.Forms(), ::testing::ElementsAre("alpha://X"));
}

TEST(SourceRegistryTest, AnUnknownSchemeListsTheKnownForms) {
  SourceRegistry r;
  int made = 0;
  ASSERT_TRUE(r.Register("beta", "beta://Y", Making(&made)).ok());
  ASSERT_TRUE(r.Register("alpha", "alpha://X", Making(&made)).ok());
  const absl::Status s = r.Create({"gamma", "x", {}}, {}).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("'gamma://'"));
  EXPECT_THAT(s.message(), HasSubstr("alpha://X, beta://Y or none"));
  EXPECT_EQ(made, 0);
}

}  // namespace
}  // namespace legd
