#include "drivers/bag/ros2_bag_files.h"

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/subprocess.h"

namespace legd::bag {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Storage = Ros2BagFiles::Storage;

class Ros2BagFilesTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir(); }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Dir(const std::string& name) {
    fs::create_directories(dir_ + "/" + name);
    return dir_ + "/" + name;
  }
  static void Sqlite(const std::string& path) {
    std::ofstream(path, std::ios::binary)
        << std::string("SQLite format 3\0", 16) << std::string(84, '\0');
  }
  static void Mcap(const std::string& path) {
    std::ofstream(path, std::ios::binary) << "\x89MCAP0\r\n" << std::string(8, '\0');
  }
  static void Metadata(const std::string& dir, const std::string& body) {
    std::ofstream(dir + "/metadata.yaml") << "rosbag2_bagfile_information:\n" << body;
  }

  std::string dir_;
};

TEST_F(Ros2BagFilesTest, FilesInTheOrderTheMetadataListsThem) {
  const std::string bag = Dir("walk");
  Sqlite(bag + "/walk_1.db3");
  Sqlite(bag + "/walk_0.db3");
  Metadata(bag,
           "  version: 8\n  storage_identifier: sqlite3\n  compression_format: \"\"\n  "
           "compression_mode: \"\"\n"
           "  relative_file_paths:\n    - walk_1.db3\n    - walk_0.db3\n");
  auto files = FindRos2BagFiles(bag);
  ASSERT_TRUE(files.ok()) << files.status();
  ASSERT_EQ(files->files.size(), 2u);
  EXPECT_EQ(files->files[0].path, bag + "/walk_1.db3");
  EXPECT_EQ(files->files[0].storage, Storage::kSqlite3);
  EXPECT_FALSE(files->zstd_messages);
  EXPECT_TRUE(IsRos2Bag(bag));
}

TEST_F(Ros2BagFilesTest, FoxyPathsCarryTheDirectoryName) {
  const std::string bag = Dir("old");
  Sqlite(bag + "/old_0.db3");
  Metadata(bag, "  version: 4\n  relative_file_paths:\n    - old/old_0.db3\n");
  auto files = FindRos2BagFiles(bag);
  ASSERT_TRUE(files.ok()) << files.status();
  EXPECT_EQ(files->files[0].path, bag + "/old_0.db3");
}

TEST_F(Ros2BagFilesTest, StorageIsToldByTheFirstBytes) {
  const std::string bag = Dir("mixed");
  Mcap(bag + "/mixed_0.mcap");
  auto one = FindRos2BagFiles(bag + "/mixed_0.mcap");
  ASSERT_TRUE(one.ok()) << one.status();
  EXPECT_EQ(one->files[0].storage, Storage::kMcap);
  std::ofstream(bag + "/fake.db3") << "not sqlite";
  EXPECT_FALSE(IsRos2Bag(bag + "/fake.db3"));
  EXPECT_THAT(std::string(FindRos2BagFiles(bag + "/fake.db3").status().message()),
              HasSubstr("neither"));
}

TEST_F(Ros2BagFilesTest, WithoutMetadataSplitsGoByNumber) {
  const std::string bag = Dir("lost");
  for (int i : {10, 2, 0, 1}) Sqlite(bag + "/lost_" + std::to_string(i) + ".db3");
  std::ofstream(bag + "/notes.txt") << "ignored";
  auto files = FindRos2BagFiles(bag);
  ASSERT_TRUE(files.ok()) << files.status();
  ASSERT_EQ(files->files.size(), 4u);
  EXPECT_THAT(files->files[2].path, HasSubstr("lost_2.db3"));
  EXPECT_THAT(files->files[3].path, HasSubstr("lost_10.db3"));
  EXPECT_EQ(FindRos2BagFiles(Dir("nothing")).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(Ros2BagFilesTest, CompressionPerMessageIsReadPerFileRefused) {
  const std::string message = Dir("message");
  Sqlite(message + "/message_0.db3");
  Metadata(message,
           "  compression_format: zstd\n  compression_mode: MESSAGE\n  relative_file_paths: "
           "[message_0.db3]\n");
  auto m = FindRos2BagFiles(message);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_TRUE(m->zstd_messages);

  const std::string file = Dir("file");
  Metadata(file,
           "  compression_format: zstd\n  compression_mode: FILE\n  relative_file_paths: "
           "[file_0.db3.zstd]\n");
  EXPECT_THAT(std::string(FindRos2BagFiles(file).status().message()),
              HasSubstr("ros2 bag convert"));

  const std::string lz4 = Dir("lz4");
  Metadata(
      lz4,
      "  compression_format: lz4\n  compression_mode: MESSAGE\n  relative_file_paths: [x.db3]\n");
  EXPECT_THAT(std::string(FindRos2BagFiles(lz4).status().message()), HasSubstr("legd reads zstd"));
}

TEST_F(Ros2BagFilesTest, BadMetadataIsAnErrorNamingIt) {
  for (const std::string& body :
       {std::string("  relative_file_paths: [unclosed\n"), std::string("  version: 8\n"),
        std::string("  relative_file_paths: {a: b}\n"),
        std::string("  relative_file_paths: [gone_0.db3]\n"),
        std::string("  relative_file_paths: [../../etc/passwd]\n"),
        std::string("  relative_file_paths: [/etc/passwd]\n")}) {
    const std::string bag = Dir("bad");
    Metadata(bag, body);
    auto files = FindRos2BagFiles(bag);
    ASSERT_FALSE(files.ok()) << body;
    EXPECT_THAT(std::string(files.status().message()), HasSubstr("metadata.yaml")) << body;
  }
  const std::string not_info = Dir("not_info");
  std::ofstream(not_info + "/metadata.yaml") << "something_else: 1\n";
  EXPECT_THAT(std::string(FindRos2BagFiles(not_info).status().message()),
              HasSubstr("rosbag2_bagfile_information"));
}

}  // namespace
}  // namespace legd::bag
