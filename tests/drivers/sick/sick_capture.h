#pragma once

// The real SICK data of ../shared/data/sick (LEGD_DATA_DIR; never copied
// into the repository): one LMS511 CoLa-B LMDscandata frame as hex, and
// the recorded CoLa-B answers of an LMS5xx by command (sick_scan_xd's test
// server, sick/README.md).

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/subprocess.h"

namespace legd::sick::testing {

inline std::string SickDataPath(const std::string& name) {
  return legd::testing::DataDir() + "/sick/" + name;
}

inline std::string FromHex(const std::string& hex) {
  std::string out;
  for (size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The whole frame (magic, length, payload, checksum) of the real telegram.
inline std::string Lms511Frame() {
  std::string hex = ReadFile(SickDataPath("lms511_lmdscandata_cola_b.hex"));
  while (!hex.empty() && (hex.back() == '\n' || hex.back() == '\r' || hex.back() == ' '))
    hex.pop_back();
  return FromHex(hex);
}

// Command ("sMN SetAccessMode") -> the whole recorded answer frame.
inline std::map<std::string, std::string> Lms5xxAnswers() {
  std::map<std::string, std::string> out;
  const auto j =
      nlohmann::json::parse(ReadFile(SickDataPath("lms5xx_cola_b_answers.json")), nullptr, false);
  EXPECT_TRUE(j.is_object());
  if (!j.is_object()) return out;
  for (const auto& [k, v] : j.items()) out[k] = FromHex(v.get<std::string>());
  return out;
}

inline absl::Span<const uint8_t> Bytes(const std::string& s) {
  return absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

}  // namespace legd::sick::testing
