#include "server/perception/leg_classifier_factory.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::perception {
namespace {

using ::testing::HasSubstr;

TEST(LegClassifierFactoryTest, OnlyTheGeometricClassifierRunsWithoutAModel) {
  EXPECT_FALSE(ClassifierNeedsModel(v1::CLASSIFIER_KIND_GEOMETRIC));
  for (auto kind :
       {v1::CLASSIFIER_KIND_SVDD, v1::CLASSIFIER_KIND_DWSVDD, v1::CLASSIFIER_KIND_DEFAULT}) {
    EXPECT_TRUE(ClassifierNeedsModel(kind)) << v1::ClassifierKind_Name(kind);
    v1::ClassifierConfig config;
    config.set_kind(kind);
    auto c = CreateLegClassifier(config, nullptr);
    ASSERT_FALSE(c.ok());
    EXPECT_THAT(std::string(c.status().message()), HasSubstr("needs a model file"));
  }
  v1::ClassifierConfig geometric;
  geometric.set_kind(v1::CLASSIFIER_KIND_GEOMETRIC);
  auto g = CreateLegClassifier(geometric, nullptr);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ((*g)->name(), "geometric");
}

TEST(LegClassifierFactoryTest, AModelOfAnotherKindIsAnErrorNotASubstitution) {
  v1::ClassifierConfig config;
  config.set_kind(v1::CLASSIFIER_KIND_DWSVDD);
  v1::LegModel svdd;
  svdd.set_kind(v1::MODEL_KIND_SVDD);
  auto c = CreateLegClassifier(config, &svdd);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(std::string(c.status().message()),
              HasSubstr("given a model of kind MODEL_KIND_SVDD"));
  config.set_kind(v1::CLASSIFIER_KIND_UNSPECIFIED);
  EXPECT_FALSE(CreateLegClassifier(config, &svdd).ok());
}

TEST(LegClassifierFactoryTest, NamesRoundTrip) {
  for (const char* name : {"geometric", "svdd", "dwsvdd", "default"}) {
    auto kind = ClassifierKindFromName(name);
    ASSERT_TRUE(kind.ok()) << name;
    EXPECT_EQ(ClassifierName(*kind), name);
  }
  EXPECT_THAT(std::string(ClassifierKindFromName("rbf").status().message()),
              HasSubstr("unknown classifier 'rbf'"));
  EXPECT_EQ(ClassifierName(v1::CLASSIFIER_KIND_UNSPECIFIED), "unspecified");
}

}  // namespace
}  // namespace legd::perception
