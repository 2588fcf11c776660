#include "server/perception/model_codec.h"

#include <zlib.h>

#include <cstring>

#include "absl/strings/str_cat.h"

namespace legd::perception {
namespace {

constexpr char kMagic[4] = {'L', 'G', 'D', 'M'};
constexpr size_t kHeaderSize = 16;

void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

uint32_t GetU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

uint32_t Crc32(const uint8_t* data, size_t n) {
  return static_cast<uint32_t>(crc32(crc32(0L, Z_NULL, 0), data, static_cast<uInt>(n)));
}

}  // namespace

std::string EncodeLegModel(const v1::LegModel& model) {
  v1::LegModel m = model;
  m.set_format_version(kLegModelFormatVersion);
  const std::string payload = m.SerializeAsString();
  std::string out(kMagic, 4);
  PutU32(&out, kLegModelFormatVersion);
  PutU32(&out, static_cast<uint32_t>(payload.size()));
  PutU32(&out, Crc32(reinterpret_cast<const uint8_t*>(payload.data()), payload.size()));
  out += payload;
  return out;
}

absl::StatusOr<v1::LegModel> DecodeLegModel(absl::Span<const uint8_t> bytes) {
  if (bytes.size() < kHeaderSize) {
    return absl::DataLossError(
        absl::StrCat("leg model: ", bytes.size(), " bytes is shorter than the 16-byte header"));
  }
  if (std::memcmp(bytes.data(), kMagic, 4) != 0) {
    return absl::DataLossError("leg model: bad magic (not a legd model file)");
  }
  const uint32_t version = GetU32(bytes.data() + 4);
  if (version != kLegModelFormatVersion) {
    return absl::FailedPreconditionError(
        absl::StrCat("leg model: format version ", version, ", this legd reads version ",
                     kLegModelFormatVersion, "; retrain with this legd-train"));
  }
  const uint32_t length = GetU32(bytes.data() + 8);
  if (bytes.size() - kHeaderSize != length) {
    return absl::DataLossError(absl::StrCat("leg model: header says ", length,
                                            " payload bytes, file has ", bytes.size() - kHeaderSize,
                                            " (truncated?)"));
  }
  const uint8_t* payload = bytes.data() + kHeaderSize;
  if (Crc32(payload, length) != GetU32(bytes.data() + 12)) {
    return absl::DataLossError("leg model: checksum mismatch (corrupt file)");
  }
  v1::LegModel m;
  if (!m.ParseFromArray(payload, static_cast<int>(length))) {
    return absl::DataLossError("leg model: payload is not a LegModel");
  }
  if (m.format_version() != kLegModelFormatVersion) {
    return absl::FailedPreconditionError(
        absl::StrCat("leg model: payload format version ", m.format_version()));
  }
  return m;
}

}  // namespace legd::perception
