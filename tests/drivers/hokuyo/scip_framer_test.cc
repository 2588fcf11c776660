// Replies cut out of a byte stream that arrives in any pieces, with
// garbage between them (pitfall §C11.4).

#include "drivers/hokuyo/scip_framer.h"

#include <random>
#include <vector>

#include "drivers/hokuyo/scip_codec.h"
#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

absl::Span<const uint8_t> Bytes(const std::string& s) {
  return absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

std::vector<std::string> Replies() {
  std::vector<std::string> out = {EncodeScipReply({"MD0000108000000", "00", {}}),
                                  EncodeScipReply({"PP", "00", {"DMIN:23;", "ARES:1440;"}})};
  for (int i = 0; i < 5; ++i) {
    ScipReply r{"MD0000108000000", "99", {EncodeScipValue(static_cast<uint32_t>(25 * i), 4)}};
    for (const std::string& b : SplitScipPayload(std::string(3243, static_cast<char>('0' + i))))
      r.lines.push_back(b);
    out.push_back(EncodeScipReply(r));
  }
  return out;
}

std::vector<std::string> Drain(ScipFramer* f) {
  std::vector<std::string> out;
  std::string block;
  while (f->Next(&block)) out.push_back(block);
  return out;
}

TEST(ScipFramerTest, RepliesInRandomPiecesComeOutWhole) {
  const std::vector<std::string> replies = Replies();
  std::string stream;
  for (const std::string& r : replies) stream += r;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    ScipFramer f;
    std::vector<std::string> got;
    for (size_t at = 0; at < stream.size();) {
      const size_t n = std::min<size_t>(stream.size() - at, 1 + rng() % 200);
      f.Append(Bytes(stream.substr(at, n)));
      for (std::string& b : Drain(&f)) got.push_back(std::move(b));
      at += n;
    }
    EXPECT_EQ(got, replies);
    EXPECT_EQ(f.resyncs(), 0u);
    EXPECT_EQ(f.buffered(), 0u);
  }
}

TEST(ScipFramerTest, BinaryGarbageBeforeAnEchoIsCutAndCounted) {
  const std::vector<std::string> replies = Replies();
  ScipFramer f;
  f.Append(Bytes(std::string("garbage\x01\xff\x80") + replies[0] + "\n\n\n" + replies[1]));
  const std::vector<std::string> got = Drain(&f);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], replies[0]);
  EXPECT_EQ(got[1], replies[1]);
  EXPECT_EQ(f.resyncs(), 1u);
  EXPECT_GE(f.skipped_bytes(), 10u);
}

// Printable garbage glued to an echo cannot be told from it here; the
// block comes out with it, for the stream to cut at the expected echo.
TEST(ScipFramerTest, PrintableGarbageStaysInTheEcho) {
  ScipFramer f;
  f.Append(Bytes("xyz" + Replies()[0]));
  const std::vector<std::string> got = Drain(&f);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].substr(0, 5), "xyzMD");
}

TEST(ScipFramerTest, EndlessGarbageIsBounded) {
  ScipFramer f;
  std::mt19937 rng(5);
  std::string junk(4096, '\0');
  for (int i = 0; i < 100; ++i) {
    for (char& c : junk) c = static_cast<char>('0' + rng() % 64);  // no line feeds
    f.Append(Bytes(junk));
    EXPECT_LE(f.buffered(), ScipFramer::kMaxBlock + junk.size());
  }
  EXPECT_GT(f.resyncs(), 0u);
  f.Append(Bytes("\n\n" + Replies()[1]));
  const std::vector<std::string> got = Drain(&f);
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.back(), Replies()[1]);
}

}  // namespace
}  // namespace legd::hokuyo
