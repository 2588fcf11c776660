// The SCIP character encoding, sums and reply layout against the examples
// in device-protocols.md §C1 and §C5 (the spec's own vectors, re-computed
// there, and the sums of a real UTM-30LX-EW PP reply).

#include "drivers/hokuyo/scip_codec.h"

#include <random>

#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

absl::Span<const uint8_t> Bytes(const std::string& s) {
  return absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

TEST(ScipCodecTest, TheSpecsEncodingExamples) {
  EXPECT_EQ(EncodeScipValue(1234, 2), "CB");
  EXPECT_EQ(EncodeScipValue(5432, 3), "1Dh");
  EXPECT_EQ(EncodeScipValue(16000000, 4), "m2@0");
  EXPECT_EQ(EncodeScipValue(25, 4), "000I");
  EXPECT_EQ(*DecodeScipValue("CB"), 1234u);
  EXPECT_EQ(*DecodeScipValue("1Dh"), 5432u);
  EXPECT_EQ(*DecodeScipValue("m2@0"), 16000000u);
  EXPECT_EQ(*DecodeScipValue("000I"), 25u);
}

TEST(ScipCodecTest, WidthsHoldTheirRangeAndClampBeyondIt) {
  EXPECT_EQ(*DecodeScipValue(EncodeScipValue(4095, 2)), 4095u);
  EXPECT_EQ(*DecodeScipValue(EncodeScipValue(262143, 3)), 262143u);
  EXPECT_EQ(*DecodeScipValue(EncodeScipValue(16777215, 4)), 16777215u);
  EXPECT_EQ(EncodeScipValue(4096, 2), "oo");  // the largest 2-character value
  for (uint32_t v : {0u, 1u, 63u, 64u, 65533u, 100000u})
    EXPECT_EQ(*DecodeScipValue(EncodeScipValue(v, 3)), v);
}

TEST(ScipCodecTest, CharactersOutsideTheAlphabetAndBadWidthsAreErrors) {
  EXPECT_EQ(DecodeScipValue("0p").status().code(), absl::StatusCode::kDataLoss);  // 0x70
  EXPECT_EQ(DecodeScipValue("/0").status().code(), absl::StatusCode::kDataLoss);  // 0x2F
  EXPECT_EQ(DecodeScipValue("").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeScipValue("00000").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ScipCodecTest, StatusSums) {
  EXPECT_EQ(ScipChecksum("00"), 'P');
  EXPECT_EQ(ScipChecksum("99"), 'b');
  EXPECT_EQ(ScipChecksum("02"), 'R');
  EXPECT_EQ(ScipChecksum("0E"), 'e');
  EXPECT_EQ(ScipChecksum("000I"), 'I');
}

// The sums of a real UTM-30LX-EW PP reply leave out the ';' (§C11.1).
TEST(ScipCodecTest, KeyValueSumsExcludeTheSemicolon) {
  EXPECT_EQ(ScipChecksum("DMIN:23"), '7');
  EXPECT_EQ(ScipChecksum("ARES:1440"), '^');
  EXPECT_EQ(ScipChecksum("SCAN:2400"), 'U');
  const std::string pp = "PP\n00P\nDMIN:23;7\nARES:1440;^\nSCAN:2400;U\n\n";
  auto r = ParseScipReply(Bytes(pp));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->Command(), "PP");
  EXPECT_EQ(r->status, "00");
  ASSERT_EQ(r->lines.size(), 3u);
  EXPECT_EQ(r->lines[1], "ARES:1440;");
  // The same line summed with its ';' is what a wrong emulator sends.
  const std::string wrong = "PP\n00P\nDMIN:23;" + std::string(1, ScipChecksum("DMIN:23;")) + "\n\n";
  EXPECT_EQ(ParseScipReply(Bytes(wrong)).status().code(), absl::StatusCode::kDataLoss);
}

TEST(ScipCodecTest, ABadSumNamesTheLine) {
  const std::string bad = "MD0000108000000\n99b\n000II\n0;0\n\n";  // "0;" sums to '['
  auto r = ParseScipReply(Bytes(bad));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(r.status().message().find("line 4"), std::string::npos) << r.status();
  EXPECT_NE(r.status().message().find("bad checksum"), std::string::npos) << r.status();
  auto s = ParseScipReply(Bytes(std::string("QT\n00Q\n\n")));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("line 2"), std::string::npos) << s.status();
}

TEST(ScipCodecTest, EncodedRepliesParseBack) {
  ScipReply r{"MD0000108000000", "99", {"000I"}};
  for (const std::string& block : SplitScipPayload(std::string(130, '0'))) r.lines.push_back(block);
  ASSERT_EQ(r.lines.size(), 4u);  // 64 + 64 + 2
  EXPECT_EQ(r.lines[3].size(), 2u);
  const std::string bytes = EncodeScipReply(r);
  EXPECT_EQ(bytes.substr(0, 25), "MD0000108000000\n99b\n000II");
  auto back = ParseScipReply(Bytes(bytes));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->echo, r.echo);
  EXPECT_EQ(back->lines, r.lines);
  const ScipReply pp{"PP", "00", {"DMIN:23;", "ARES:1440;"}};
  EXPECT_EQ(EncodeScipReply(pp), "PP\n00P\nDMIN:23;7\nARES:1440;^\n\n");
}

TEST(ScipCodecTest, CommandCodes) {
  EXPECT_EQ((ScipReply{"MD0000108000000;x", "", {}}).Command(), "MD");
  EXPECT_EQ((ScipReply{"TM1", "", {}}).Command(), "TM1");
  EXPECT_EQ((ScipReply{"%ST", "", {}}).Command(), "%ST");
  EXPECT_EQ((ScipReply{"Q", "", {}}).Command(), "Q");
}

TEST(ScipCodecTest, MalformedBlocksAreErrorsNeverCrashes) {
  for (const std::string& s : {std::string(""), std::string("\n\n"), std::string("QT\n\n"),
                               std::string("QT\n00P\n"), std::string("QT\n0\n\n"),
                               std::string("Q\x01\n00P\n\n"), std::string("MD\n99b\n\x7f\n\n")}) {
    EXPECT_FALSE(ParseScipReply(Bytes(s)).ok()) << s;
  }
  std::mt19937 rng(7);
  for (int i = 0; i < 20000; ++i) {
    std::string s(rng() % 40, '\0');
    for (char& c : s) c = "0P\n;:b9MDQT"[rng() % 11];
    (void)ParseScipReply(Bytes(s + "\n\n"));
  }
}

}  // namespace
}  // namespace legd::hokuyo
