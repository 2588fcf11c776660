// ROS 2 bags read back: the leg_tracker benchmark bag carried over to
// rosbag2 by independent tools (Debian's python3-rosbag reads the ROS 1 bag;
// @foxglove/rosmsg2-serialization, sql.js and @mcap/core write the ROS 2
// one) must give the very dataset the ROS 1 bag gives.

#include "drivers/bag/ros2_bag_reader.h"

#include <sqlite3.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "drivers/bag/annotated_bag.h"
#include "drivers/bag/bag_reader.h"
#include "drivers/bag/ros2_bag_files.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "mcap/writer.hpp"
#include "tests/testing/subprocess.h"

namespace legd::bag {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string Ros1Bag() {
  return legd::testing::DataDir() + "/leg_tracker_benchmarks/general_tracking_moving_1.bag";
}

std::string Node() {
  const char* node = std::getenv("LEGD_NODE");
  return node != nullptr ? node : "/usr/bin/node";
}

class Ros2BagReaderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::MakeTempDir());
    const std::string src = testing::SourceDir();
    jsonl_ = new std::string(*dir_ + "/messages.jsonl");
    const auto py = testing::RunCommand(
        {"/bin/sh", "-c",
         "/usr/bin/python3 " + src + "/tests/drivers/bag/ros1_bag_to_jsonl.py " + Ros1Bag() +
             " > " + *jsonl_},
        *dir_, absl::Seconds(120));
    ASSERT_EQ(py.exit_code, 0) << py.err;
    Write("sqlite3", "db3_split", "--split=15000");
    Write("mcap", "mcap", "");
    Write("sqlite3", "db3_zstd", "--compress=message");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete jsonl_;
  }

  static void Write(const std::string& storage, const std::string& name, const std::string& extra,
                    const std::string& input = "") {
    const std::string js = testing::SourceDir() + "/tests/js";
    ASSERT_TRUE(fs::exists(js + "/node_modules/sql.js"))
        << js << "/node_modules is missing: run scripts/install-deps";
    const auto r = testing::RunCommand(
        {"/bin/sh", "-c",
         Node() + " " + js + "/write_ros2_bag.mjs --storage=" + storage + " --out=" + *dir_ + "/" +
             name + " " + extra + " < " + (input.empty() ? *jsonl_ : input)},
        *dir_, absl::Seconds(120));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }

  static std::string Bag(const std::string& name) { return *dir_ + "/" + name; }

  static void ExpectSameDataset(const AnnotatedDataset& ros1, const std::string& path) {
    auto ros2 = LoadAnnotatedBag(path);
    ASSERT_TRUE(ros2.ok()) << ros2.status();
    EXPECT_EQ(ros2->scan_topic, ros1.scan_topic);
    EXPECT_EQ(ros2->frame_id, ros1.frame_id);
    EXPECT_EQ(ros2->has_odometry, ros1.has_odometry);
    EXPECT_EQ(ros2->ground_truth_records, ros1.ground_truth_records);
    ASSERT_EQ(ros2->frames.size(), ros1.frames.size());
    for (size_t i = 0; i < ros1.frames.size(); ++i) {
      const ScanFrame& a = ros1.frames[i];
      const ScanFrame& b = ros2->frames[i];
      SCOPED_TRACE(i);
      EXPECT_EQ(b.scan.sequence, i);
      EXPECT_EQ(b.bag_time, a.bag_time);
      EXPECT_EQ(b.scan.acquisition_time, a.scan.acquisition_time);
      EXPECT_EQ(b.scan.angle_min_rad, a.scan.angle_min_rad);
      EXPECT_EQ(b.scan.angle_increment_rad, a.scan.angle_increment_rad);
      EXPECT_EQ(b.scan.range_min_m, a.scan.range_min_m);
      EXPECT_EQ(b.scan.range_max_m, a.scan.range_max_m);
      // Bit for bit: NaN and inf stay what the sensor wrote.
      ASSERT_EQ(b.scan.ranges_m.size(), a.scan.ranges_m.size());
      EXPECT_EQ(std::memcmp(b.scan.ranges_m.data(), a.scan.ranges_m.data(),
                            a.scan.ranges_m.size() * sizeof(float)),
                0);
      EXPECT_EQ(b.scan.intensities, a.scan.intensities);
      EXPECT_EQ(b.scan.beam_time_offset_s, a.scan.beam_time_offset_s);
      ASSERT_EQ(b.sensor_pose.has_value(), a.sensor_pose.has_value());
      if (a.sensor_pose) {
        EXPECT_EQ(b.sensor_pose->x, a.sensor_pose->x);
        EXPECT_EQ(b.sensor_pose->y, a.sensor_pose->y);
        EXPECT_EQ(b.sensor_pose->yaw, a.sensor_pose->yaw);
      }
      EXPECT_EQ(b.annotated, a.annotated);
      ASSERT_EQ(b.ground_truth.size(), a.ground_truth.size());
      for (size_t k = 0; k < a.ground_truth.size(); ++k) {
        EXPECT_EQ(b.ground_truth[k].id, a.ground_truth[k].id);
        EXPECT_EQ(b.ground_truth[k].x, a.ground_truth[k].x);
        EXPECT_EQ(b.ground_truth[k].y, a.ground_truth[k].y);
      }
    }
  }

  static std::string* dir_;
  static std::string* jsonl_;
};
std::string* Ros2BagReaderTest::dir_ = nullptr;
std::string* Ros2BagReaderTest::jsonl_ = nullptr;

TEST_F(Ros2BagReaderTest, EachStorageGivesTheDatasetOfTheRos1Bag) {
  auto ros1 = LoadAnnotatedBag(Ros1Bag());
  ASSERT_TRUE(ros1.ok()) << ros1.status();
  ASSERT_EQ(ros1->frames.size(), 873u);
  ASSERT_TRUE(ros1->has_odometry);
  // Three split SQLite files, one MCAP file, per-message zstd.
  ASSERT_EQ(FindRos2BagFiles(Bag("db3_split"))->files.size(), 3u);
  for (const char* name : {"db3_split", "mcap", "db3_zstd"}) {
    SCOPED_TRACE(name);
    ExpectSameDataset(*ros1, Bag(name));
  }
}

// What a ROS 2 user sees: legd-eval scores the carried-over bag exactly as
// the ROS 1 original (the same scoring given explicitly: it is chosen from
// the name only for the published bags).
TEST_F(Ros2BagReaderTest, LegdEvalScoresTheRos2BagAsTheRos1Bag) {
  auto eval = [](const std::string& dataset) {
    const auto r = testing::RunCommand({testing::BinaryPath("legd-eval"), "--dataset=" + dataset,
                                        "--annotated=all", "--bearing_window_deg=-80,12", "--json"},
                                       *dir_, absl::Seconds(120));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    // Everything but the path and the time it took.
    std::string out = r.out;
    for (const char* key : {"\"dataset\"", "\"mean_ms_per_scan\"", "\"median_ms_per_scan\""}) {
      const size_t at = out.find(key);
      if (at == std::string::npos) continue;
      out.erase(at, out.find_first_of(",}", at) - at);
    }
    return out;
  };
  const std::string ros1 = eval(Ros1Bag());
  EXPECT_THAT(ros1, HasSubstr("\"frames\":873"));
  EXPECT_EQ(eval("bag://" + Bag("mcap")), ros1);
  EXPECT_EQ(eval("bag://" + Bag("db3_split")), ros1);
}

TEST_F(Ros2BagReaderTest, ReadsOneFileAndADirectoryWithoutItsMetadata) {
  size_t scans = 0, odometry = 0;
  BagVisitor v;
  v.on_scan = [&](const std::string& topic, absl::Time, const std::string& frame, LaserScan) {
    EXPECT_EQ(topic, "/scan");
    EXPECT_EQ(frame, "left_laser");
    ++scans;
  };
  v.on_odometry = [&](const std::string&, absl::Time, absl::Time, const Pose2d&) { ++odometry; };
  ASSERT_TRUE(ReadBag(Bag("mcap/mcap_0.mcap"), {"/scan", "/odom"}, v).ok());
  EXPECT_EQ(scans, 873u);
  EXPECT_EQ(odometry, 11561u);

  const std::string copy = Bag("no_metadata");
  fs::copy(Bag("db3_split"), copy);
  fs::remove(copy + "/metadata.yaml");
  auto files = FindRos2BagFiles(copy);
  ASSERT_TRUE(files.ok()) << files.status();
  ASSERT_EQ(files->files.size(), 3u);
  EXPECT_THAT(files->files[2].path, HasSubstr("db3_split_2.db3"));
  scans = 0;
  ASSERT_TRUE(ReadBag(copy, {"/scan"}, v).ok());
  EXPECT_EQ(scans, 873u);
}

void Sql(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK)
      << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

TEST_F(Ros2BagReaderTest, ADamagedMessageIsAnErrorNamingIt) {
  const std::string copy = Bag("damaged");
  fs::copy(Bag("db3_split"), copy);
  fs::rename(copy + "/db3_split_0.db3", copy + "/damaged_0.db3");
  fs::remove(copy + "/metadata.yaml");
  const std::string db = copy + "/damaged_0.db3";
  Sql(db,
      "UPDATE messages SET data = substr(data, 1, 40) WHERE id = (SELECT MIN(m.id) FROM messages m "
      "JOIN topics t "
      "ON m.topic_id = t.id WHERE t.name = '/scan')");
  auto ds = LoadAnnotatedBag(copy);
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(
      std::string(ds.status().message()),
      AllOf(HasSubstr("damaged_0.db3: message "), HasSubstr("/scan, sensor_msgs/msg/LaserScan"),
            HasSubstr("time_increment: needs 4 bytes at byte 40 of a 40-byte message")));

  Sql(db, "UPDATE topics SET type = 'std_msgs/msg/String' WHERE name = '/odom'");
  Sql(db,
      "UPDATE messages SET data = x'00' WHERE topic_id = (SELECT id FROM topics WHERE name = "
      "'/scan')");
  BagVisitor v;
  auto odom = ReadBag(copy, {"/odom"}, v);
  EXPECT_THAT(std::string(odom.message()),
              HasSubstr("/odom has unsupported type std_msgs/msg/String"));

  Sql(db, "UPDATE topics SET serialization_format = 'protobuf' WHERE name = '/tf'");
  EXPECT_THAT(std::string(ReadBag(copy, {"/tf"}, v).message()),
              HasSubstr("/tf is stored as 'protobuf', not CDR"));
}

TEST_F(Ros2BagReaderTest, RefusesWhatIsNotAReadableRos2Bag) {
  BagVisitor v;
  // legd's own recordings are protobuf MCAP: they replay with mcap://.
  const std::string own = Bag("own.mcap");
  {
    mcap::McapWriter writer;
    ASSERT_TRUE(writer.open(own, mcap::McapWriterOptions("")).ok());
    // Some schema bytes: the library copies them from data() unchecked.
    mcap::Schema schema("legd.v1.Scan", "protobuf", std::string("\x0a\x00", 2));
    writer.addSchema(schema);
    mcap::Channel channel("/scan", "protobuf", schema.id);
    writer.addChannel(channel);
    mcap::Message m;
    m.channelId = channel.id;
    const std::byte payload[1] = {};
    m.data = payload;
    m.dataSize = 1;
    ASSERT_TRUE(writer.write(m).ok());
    writer.close();
  }
  EXPECT_THAT(ReadBag(own, {"/scan"}, v).message(), HasSubstr("mcap://"));

  const std::string compressed = Bag("file_compressed");
  fs::create_directory(compressed);
  std::ofstream(compressed + "/metadata.yaml")
      << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  "
         "compression_format: zstd\n"
         "  compression_mode: FILE\n  relative_file_paths:\n    - file_compressed_0.db3.zstd\n";
  EXPECT_THAT(ReadBag(compressed, {"/scan"}, v).message(), HasSubstr("ros2 bag convert"));

  const std::string bad_yaml = Bag("bad_yaml");
  fs::create_directory(bad_yaml);
  std::ofstream(bad_yaml + "/metadata.yaml") << "rosbag2_bagfile_information: [unclosed\n";
  EXPECT_THAT(ReadBag(bad_yaml, {"/scan"}, v).message(), HasSubstr("metadata.yaml"));

  const std::string missing = Bag("missing_file");
  fs::create_directory(missing);
  std::ofstream(missing + "/metadata.yaml")
      << "rosbag2_bagfile_information:\n  relative_file_paths:\n    - missing_file_0.db3\n";
  auto gone = ReadBag(missing, {"/scan"}, v);
  EXPECT_EQ(gone.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(gone.message(), HasSubstr("missing_file_0.db3"));

  EXPECT_FALSE(ReadBag(Bag("empty_dir_that_is_not_there"), {"/scan"}, v).ok());
  fs::create_directory(Bag("empty"));
  EXPECT_EQ(ReadBag(Bag("empty"), {"/scan"}, v).code(), absl::StatusCode::kNotFound);
  // Neither format: the ROS 1 reader says so.
  std::ofstream(Bag("junk.db3")) << "not a database at all";
  EXPECT_FALSE(IsRos2Bag(Bag("junk.db3")));
  EXPECT_FALSE(ReadBag(Bag("junk.db3"), {"/scan"}, v).ok());
  EXPECT_FALSE(IsRos2Bag(Ros1Bag()));
}

}  // namespace
}  // namespace legd::bag
