// Model files as legd reads them at start and on Daemon.ReloadModel, where
// the path comes from a client: only a regular file of a model's size.

#include "server/model_store/model_file.h"

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/subprocess.h"

namespace legd::model_store {
namespace {

using ::testing::HasSubstr;

TEST(ModelFileTest, WrittenModelsReadBackAndWhatIsNoModelIsRefused) {
  const std::string dir = testing::MakeTempDir();
  auto shipped = BuiltInLegModel(v1::CLASSIFIER_KIND_DEFAULT);
  ASSERT_TRUE(shipped.ok()) << shipped.status();
  ASSERT_TRUE(WriteLegModelFile(dir + "/m.legmodel", *shipped).ok());
  auto back = ReadLegModelFile(dir + "/m.legmodel");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->support_vectors_size(), shipped->support_vectors_size());

  EXPECT_EQ(ReadLegModelFile(dir + "/none.legmodel").status().code(), absl::StatusCode::kNotFound);
  const auto directory = ReadLegModelFile(dir);
  EXPECT_EQ(directory.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(directory.status().message(), HasSubstr("not a regular file"));
  // A device that never ends is refused before a byte is read.
  EXPECT_EQ(ReadLegModelFile("/dev/zero").status().code(), absl::StatusCode::kInvalidArgument);
  // A file far larger than any model (sparse: no disk used).
  const std::string huge = dir + "/huge.legmodel";
  std::ofstream(huge).close();
  std::filesystem::resize_file(huge, 100u << 20);
  const auto big = ReadLegModelFile(huge);
  EXPECT_EQ(big.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(big.status().message(), HasSubstr("bytes"));
  std::ofstream(dir + "/junk.legmodel") << "not a model";
  EXPECT_EQ(ReadLegModelFile(dir + "/junk.legmodel").status().code(), absl::StatusCode::kDataLoss);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd::model_store
