#include "drivers/bag/cdr_reader.h"

#include <cstring>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::bag {
namespace {

using ::testing::HasSubstr;

std::vector<uint8_t> Bytes(std::initializer_list<int> b) {
  return std::vector<uint8_t>(b.begin(), b.end());
}

TEST(CdrReaderTest, ReadsLittleEndianWithEightByteAlignmentAfterTheHeader) {
  // uint32 7, then (4 bytes of padding) a float64 1.5, then a string "ab".
  auto m = Bytes({0, 1, 0, 0, 7,    0,    0, 0, 0xee, 0xee, 0xee, 0xee, 0, 0,
                  0, 0, 0, 0, 0xf8, 0x3f, 3, 0, 0,    0,    'a',  'b',  0});
  CdrReader in(m);
  EXPECT_EQ(in.U32("a"), 7u);
  EXPECT_EQ(in.F64("b"), 1.5);
  EXPECT_EQ(in.String("c"), "ab");
  EXPECT_TRUE(in.ok()) << in.status();
  EXPECT_EQ(in.position(), m.size() - 4);
}

TEST(CdrReaderTest, ReadsBigEndian) {
  auto m = Bytes({0, 0, 0, 0, 0, 0, 0, 7, 0x3f, 0xc0, 0, 0});
  CdrReader in(m);
  EXPECT_EQ(in.U32("a"), 7u);
  EXPECT_EQ(in.F32("b"), 1.5f);
  EXPECT_TRUE(in.ok());
}

TEST(CdrReaderTest, Xcdr2AlignsEightByteValuesToFour) {
  auto m = Bytes({0, 7, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xf8, 0x3f});
  CdrReader in(m);
  EXPECT_EQ(in.U32("a"), 7u);
  EXPECT_EQ(in.F64("b"), 1.5);
  EXPECT_TRUE(in.ok()) << in.status();
}

TEST(CdrReaderTest, RefusesOtherEncapsulations) {
  for (auto m : {Bytes({0, 2, 0, 0}), Bytes({1, 1, 0, 0}), Bytes({0, 1}), Bytes({})}) {
    CdrReader in(m);
    EXPECT_FALSE(in.ok());
    EXPECT_EQ(in.U32("x"), 0u);
  }
}

TEST(CdrReaderTest, FirstFailureSticksAndNamesTheField) {
  auto m = Bytes({0, 1, 0, 0, 1, 0});
  CdrReader in(m);
  EXPECT_EQ(in.U32("ranges"), 0u);
  EXPECT_FALSE(in.ok());
  EXPECT_THAT(in.status().message(), HasSubstr("ranges"));
  EXPECT_EQ(in.F64("later"), 0.0);
  EXPECT_THAT(in.status().message(), ::testing::Not(HasSubstr("later")));
}

TEST(CdrReaderTest, StringMustEndInNulAndFit) {
  auto unterminated = Bytes({0, 1, 0, 0, 2, 0, 0, 0, 'a', 'b'});
  CdrReader a(unterminated);
  a.String("frame_id");
  EXPECT_THAT(a.status().message(), HasSubstr("NUL"));
  auto too_long = Bytes({0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 'a', 0});
  CdrReader b(too_long);
  b.String("frame_id");
  EXPECT_FALSE(b.ok());
}

TEST(CdrReaderTest, SequenceLongerThanTheMessageAllocatesNothing) {
  auto m = Bytes({0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f, 0, 0, 0, 0});
  CdrReader in(m);
  EXPECT_EQ(in.SequenceLength("ranges", 4), 0u);
  EXPECT_THAT(in.status().message(), HasSubstr("longer than"));
}

TEST(CdrReaderTest, FloatArraysAndSkips) {
  auto m = Bytes({0, 1, 0, 0, 0, 0, 0x80, 0x3f, 0, 0, 0, 0x40, 0, 0,
                  0, 0, 0, 0, 0, 0, 0,    0,    0, 0, 0, 0,    0, 0});
  CdrReader in(m);
  float v[2];
  in.F32Array("ranges", 2, v);
  EXPECT_EQ(v[0], 1.0f);
  EXPECT_EQ(v[1], 2.0f);
  in.SkipF64("covariance", 2);
  EXPECT_TRUE(in.ok());
  in.SkipF64("covariance", 1);
  EXPECT_FALSE(in.ok());
}

}  // namespace
}  // namespace legd::bag
