// The stream framer on the real capture: packets found again in a TCP byte
// stream torn into random writes, with and without garbage between them.

#include "drivers/r2000/stream_framer.h"

#include <algorithm>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "tests/drivers/r2000/r2000_capture.h"

namespace legd::r2000 {
namespace {

using testing::ReadCapture;

std::vector<uint8_t> Stream(const std::vector<std::vector<uint8_t>>& packets, std::mt19937* rng,
                            bool garbage) {
  std::vector<uint8_t> s;
  std::uniform_int_distribution<int> byte(0, 255), len(0, 40);
  for (const auto& p : packets) {
    if (garbage) {
      for (int i = len(*rng); i > 0; --i) s.push_back(static_cast<uint8_t>(byte(*rng)));
      // A false start: the magic, then junk.
      s.insert(s.end(), {0x5C, 0xA2, 0x43, 0x00, 0x01});
    }
    s.insert(s.end(), p.begin(), p.end());
  }
  return s;
}

TEST(StreamFramerTest, ResynchronisesAfterGarbageAndTornWrites) {
  const auto raw = ReadCapture("dump_r2000_C_large.txt");
  std::mt19937 rng(5);
  for (bool garbage : {false, true}) {
    const auto s = Stream(raw, &rng, garbage);
    StreamFramer f;
    std::vector<std::vector<uint8_t>> out;
    std::uniform_int_distribution<size_t> chunk(1, 3000);
    for (size_t pos = 0; pos < s.size();) {
      const size_t n = std::min(chunk(rng), s.size() - pos);
      f.Append(absl::MakeConstSpan(s.data() + pos, n));
      pos += n;
      std::vector<uint8_t> p;
      while (f.Next(&p)) out.push_back(p);
    }
    ASSERT_EQ(out.size(), raw.size()) << "garbage " << garbage;
    for (size_t i = 0; i < raw.size(); ++i) EXPECT_EQ(out[i], raw[i]);
    if (garbage) {
      EXPECT_GT(f.resyncs(), 0u);
    } else {
      EXPECT_EQ(f.resyncs(), 0u);
    }
  }
}

}  // namespace
}  // namespace legd::r2000
