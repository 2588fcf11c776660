#include "server/model_store/model_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "server/perception/leg_classifier_factory.h"
#include "server/perception/model_codec.h"

namespace legd::embedded {
// Generated from models/*.legmodel (server/CMakeLists.txt).
extern const unsigned char model_default[], model_svdd[], model_dwsvdd[];
extern const size_t model_default_size, model_svdd_size, model_dwsvdd_size;
}  // namespace legd::embedded

namespace legd::model_store {

absl::StatusOr<v1::LegModel> BuiltInLegModel(v1::ClassifierKind kind) {
  absl::Span<const uint8_t> bytes;
  switch (kind) {
    case v1::CLASSIFIER_KIND_DEFAULT:
      bytes = absl::MakeConstSpan(embedded::model_default, embedded::model_default_size);
      break;
    case v1::CLASSIFIER_KIND_SVDD:
      bytes = absl::MakeConstSpan(embedded::model_svdd, embedded::model_svdd_size);
      break;
    case v1::CLASSIFIER_KIND_DWSVDD:
      bytes = absl::MakeConstSpan(embedded::model_dwsvdd, embedded::model_dwsvdd_size);
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("no built-in model for classifier ", perception::ClassifierName(kind)));
  }
  return perception::DecodeLegModel(bytes);
}

absl::StatusOr<v1::LegModel> ReadLegModelFile(const std::string& path) {
  // A regular file of bounded size only: the path may come from a client
  // (Daemon.ReloadModel), and /dev/zero or a FIFO would never end.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    return absl::NotFoundError(
        absl::StrCat("cannot read leg model '", path,
                     "': ", ec ? ec.message() : std::string("No such file or directory")));
  }
  if (!std::filesystem::is_regular_file(status)) {
    return absl::InvalidArgumentError(absl::StrCat("leg model '", path, "' is not a regular file"));
  }
  constexpr uintmax_t kMaxModelBytes = 64 << 20;
  if (const uintmax_t size = std::filesystem::file_size(path, ec); !ec && size > kMaxModelBytes) {
    return absl::InvalidArgumentError(absl::StrCat("leg model '", path, "' is ", size,
                                                   " bytes, more than a model's ", kMaxModelBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::NotFoundError(
        absl::StrCat("cannot read leg model '", path, "': ", std::strerror(errno)));
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  auto m = perception::DecodeLegModel(
      absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
  if (!m.ok())
    return absl::Status(m.status().code(), absl::StrCat(path, ": ", m.status().message()));
  return m;
}

absl::StatusOr<std::unique_ptr<perception::LegClassifierInterface>> LoadLegClassifier(
    const v1::ClassifierConfig& config) {
  v1::LegModel model;
  if (perception::ClassifierNeedsModel(config.kind())) {
    auto read = config.model_path().empty() ? BuiltInLegModel(config.kind())
                                            : ReadLegModelFile(config.model_path());
    if (!read.ok()) {
      return absl::Status(read.status().code(), absl::StrCat("perception.classifier.model_path: ",
                                                             read.status().message()));
    }
    model = std::move(*read);
  }
  return perception::CreateLegClassifier(config, &model);
}

absl::Status WriteLegModelFile(const std::string& path, const v1::LegModel& model) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return absl::PermissionDeniedError(absl::StrCat("cannot write ", tmp));
    out << perception::EncodeLegModel(model);
    if (!out) return absl::DataLossError(absl::StrCat("short write to ", tmp));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return absl::InternalError(absl::StrCat("cannot rename ", tmp, " to ", path));
  }
  return absl::OkStatus();
}

}  // namespace legd::model_store
