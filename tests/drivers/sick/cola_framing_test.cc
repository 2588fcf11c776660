// CoLa-A and CoLa-B framing over a TCP stream: telegrams in random pieces,
// garbage before and between them, torn telegrams, bad checksums and
// lengths, the real LMS511 frame and the CoLa-B vectors of SICK's manual.

#include "drivers/sick/cola_framing.h"

#include <random>

#include "gtest/gtest.h"
#include "tests/drivers/sick/sick_capture.h"

namespace legd::sick {
namespace {

using testing::Bytes;
using testing::FromHex;

std::vector<std::string> FrameAll(ColaFramer* f, const std::string& bytes) {
  f->Append(Bytes(bytes));
  std::vector<std::string> out;
  std::string p;
  while (f->Next(&p)) out.push_back(p);
  return out;
}

// Feeds `bytes` in random pieces of 1..max bytes and collects the payloads.
std::vector<std::string> FrameInPieces(ColaFramer* f, const std::string& bytes, uint32_t seed,
                                       size_t max) {
  std::mt19937 rng(seed);
  std::vector<std::string> out;
  std::string p;
  for (size_t at = 0; at < bytes.size();) {
    const size_t n =
        std::min(bytes.size() - at, std::uniform_int_distribution<size_t>(1, max)(rng));
    f->Append(Bytes(bytes.substr(at, n)));
    at += n;
    while (f->Next(&p)) out.push_back(p);
  }
  return out;
}

// The CoLa-B vectors of the TiM5xx operating instructions (device-protocols.md
// §D2, from SICK IM0053143): `sRN LMDscandata` is 15 payload bytes with
// checksum 05, `sEN LMDscandata 1` 17 bytes with checksum 33.
TEST(ColaFramingTest, FramesTheManualsColaBVectors) {
  EXPECT_EQ(FrameTelegram(Dialect::kColaB, std::string("sRN LMDscandata")),
            FromHex("020202020000000f73524e204c4d447363616e6461746105"));
  EXPECT_EQ(FrameTelegram(Dialect::kColaB, std::string("sEN LMDscandata \x01", 17)),
            FromHex("020202020000001173454e204c4d447363616e64617461200133"));
  EXPECT_EQ(FrameTelegram(Dialect::kColaA, std::string("sRN LMDscandata")),
            "\x02sRN LMDscandata\x03");
}

TEST(ColaFramingTest, TheRealLms511FrameChecksAndYieldsItsPayload) {
  const std::string frame = testing::Lms511Frame();
  ASSERT_EQ(frame.size(), 3553u);  // sick/README.md: payload length 3 544 + 9
  ColaFramer f(Dialect::kColaB);
  const auto out = FrameAll(&f, frame);
  ASSERT_EQ(out.size(), 1u) << f.last_error();
  EXPECT_EQ(out[0].size(), 3544u);
  EXPECT_EQ(out[0].substr(0, 16), "sSN LMDscandata ");
  EXPECT_EQ(f.resyncs(), 0u);
  EXPECT_EQ(f.bad_checksums(), 0u);
  EXPECT_EQ(f.buffered(), 0u);
}

TEST(ColaFramingTest, ColaBInRandomPiecesWithGarbageBetween) {
  const std::string frame = testing::Lms511Frame();
  // Garbage that contains 02 and even a short run of them: the framer has
  // to reject the false starts by length and checksum.
  const std::string junk("\x13\x02\x02\x37\x02\x02\x02\xff\x00", 9);
  std::string stream;
  for (int i = 0; i < 5; ++i) stream += junk + frame;
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    ColaFramer f(Dialect::kColaB);
    const auto out = FrameInPieces(&f, stream, seed, seed * 37);
    ASSERT_EQ(out.size(), 5u) << "seed " << seed << ": " << f.last_error();
    for (const auto& p : out) EXPECT_EQ(p.size(), 3544u);
    EXPECT_EQ(f.resyncs(), 5u);
    EXPECT_EQ(f.skipped_bytes(), 5 * junk.size());
  }
}

TEST(ColaFramingTest, ABadChecksumIsRejectedAndTheNextTelegramFound) {
  std::string bad = testing::Lms511Frame();
  bad.back() = static_cast<char>(bad.back() ^ 0x55);
  const std::string good = FrameTelegram(Dialect::kColaB, std::string("sAN Run \x01", 9));
  ColaFramer f(Dialect::kColaB);
  const auto out = FrameAll(&f, bad + good);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], std::string("sAN Run \x01", 9));
  EXPECT_EQ(f.bad_checksums(), 1u);
  EXPECT_NE(f.last_error().find("checksum"), std::string::npos) << f.last_error();
}

TEST(ColaFramingTest, AnOversizedLengthIsRejectedWithoutWaitingForIt) {
  // Length 0x7FFFFFFF: a framer that believed it would wait forever.
  const std::string bogus = FromHex("020202027fffffff");
  const std::string good = FrameTelegram(Dialect::kColaB, std::string("sAN Run \x01", 9));
  ColaFramer f(Dialect::kColaB);
  const auto out = FrameAll(&f, bogus + good);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(f.oversized(), 1u);
  EXPECT_NE(f.last_error().find("length"), std::string::npos) << f.last_error();
  ColaFramer zero(Dialect::kColaB);
  EXPECT_EQ(FrameAll(&zero, FromHex("0202020200000000") + good).size(), 1u);
}

TEST(ColaFramingTest, ColaAInRandomPiecesWithGarbageAndATornTelegram) {
  const std::string a = "sSN LMDscandata 1 1 1078AAA 0 0 BFD BFF";
  const std::string b = "sEA LMDscandata 1";
  // Junk before STX, a telegram torn by a reconnect (STX with no ETX before
  // the next STX), and junk between telegrams.
  const std::string stream = "junk" + FrameTelegram(Dialect::kColaA, a) + "\x02sRA Dev" +
                             FrameTelegram(Dialect::kColaA, b) + "xx" +
                             FrameTelegram(Dialect::kColaA, a);
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    ColaFramer f(Dialect::kColaA);
    const auto out = FrameInPieces(&f, stream, seed, 1 + seed % 7);
    ASSERT_EQ(out.size(), 3u) << "seed " << seed;
    EXPECT_EQ(out[0], a);
    EXPECT_EQ(out[1], b);
    EXPECT_EQ(out[2], a);
    EXPECT_EQ(f.resyncs(), 3u);
    EXPECT_EQ(f.skipped_bytes(), 4u + 8u + 2u);
  }
}

TEST(ColaFramingTest, AColaATelegramWithoutEndIsDroppedAtTheSizeLimit) {
  ColaFramer f(Dialect::kColaA);
  const std::string endless = "\x02" + std::string(kMaxTelegramSize + 10, 'A');
  EXPECT_TRUE(FrameAll(&f, endless).empty());
  EXPECT_EQ(f.oversized(), 1u);
  EXPECT_LT(f.buffered(), kMaxTelegramSize);
  EXPECT_EQ(FrameAll(&f, FrameTelegram(Dialect::kColaA, std::string("sAN Run 1"))).size(), 1u);
}

TEST(ColaFramingTest, RandomBytesNeverCrashAndStayBounded) {
  std::mt19937 rng(7);
  for (Dialect d : {Dialect::kColaA, Dialect::kColaB}) {
    ColaFramer f(d);
    std::string p;
    for (int round = 0; round < 200; ++round) {
      std::string junk(std::uniform_int_distribution<int>(1, 4000)(rng), '\0');
      // Mostly framing bytes, so that false starts are common.
      for (char& c : junk) c = static_cast<char>(rng() % 4 == 0 ? rng() & 0xFF : 2 + rng() % 2);
      f.Append(Bytes(junk));
      while (f.Next(&p)) {
      }
    }
    EXPECT_LE(f.buffered(), 2 * kMaxTelegramSize + 16);
  }
}

}  // namespace
}  // namespace legd::sick
