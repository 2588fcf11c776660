#include "server/perception/model_codec.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::perception {
namespace {

using ::testing::HasSubstr;

absl::Span<const uint8_t> Bytes(const std::string& s) {
  return absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

v1::LegModel Sample() {
  v1::LegModel m;
  m.set_kind(v1::MODEL_KIND_DWSVDD);
  m.set_feature_set(v1::FEATURE_SET_PAPER);
  m.set_gamma(0.5);
  auto* sv = m.add_support_vectors();
  sv->add_x(0.1);
  sv->add_x(-0.2);
  sv->set_coefficient(1.0);
  return m;
}

TEST(ModelCodecTest, RoundTrip) {
  const std::string bytes = EncodeLegModel(Sample());
  auto m = DecodeLegModel(Bytes(bytes));
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ(m->format_version(), kLegModelFormatVersion);
  EXPECT_EQ(m->kind(), v1::MODEL_KIND_DWSVDD);
  EXPECT_EQ(m->support_vectors(0).x(1), -0.2);
  EXPECT_EQ(EncodeLegModel(*m), bytes);
}

TEST(ModelCodecTest, TruncatedCorruptForeignAndWrongVersion) {
  const std::string bytes = EncodeLegModel(Sample());
  for (size_t n : {size_t{0}, size_t{10}, size_t{16}, bytes.size() - 1}) {
    auto r = DecodeLegModel(Bytes(bytes.substr(0, n)));
    ASSERT_FALSE(r.ok()) << n;
    EXPECT_EQ(r.status().code(), absl::StatusCode::kDataLoss) << n;
  }
  std::string corrupt = bytes;
  corrupt[20] ^= 0x40;
  auto r = DecodeLegModel(Bytes(corrupt));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("checksum"));
  r = DecodeLegModel(Bytes(std::string("ELF\x7f") + bytes.substr(4)));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("magic"));
  std::string v2 = bytes;
  v2[4] = 2;
  r = DecodeLegModel(Bytes(v2));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(r.status().message(), HasSubstr("version 2"));
}

}  // namespace
}  // namespace legd::perception
