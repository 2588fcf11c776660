#include "server/common/secure_random.h"

#include "gtest/gtest.h"

namespace legd::common {
namespace {

TEST(SecureRandomTest, GivesTwoHexDigitsPerByte) {
  auto s = SecureRandomHex(32);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->size(), 64u);
  EXPECT_EQ(s->find_first_not_of("0123456789abcdef"), std::string::npos) << *s;
}

TEST(SecureRandomTest, DrawsDiffer) {
  // 2^-256 to fail by chance; a constant or an unseeded generator fails.
  EXPECT_NE(*SecureRandomHex(32), *SecureRandomHex(32));
}

TEST(SecureRandomTest, ReadsMoreThanOneGetrandomCallGives) {
  auto s = SecureRandomHex(1000);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->size(), 2000u);
  // A short read left unfilled would leave a run of zero bytes at the end.
  EXPECT_NE(s->substr(1500), std::string(500, '0'));
}

}  // namespace
}  // namespace legd::common
