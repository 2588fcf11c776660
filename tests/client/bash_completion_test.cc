// The generated script run by bash: COMP_WORDS set as bash splits a command
// line (COMP_WORDBREAKS cuts "--frame=od" into "--frame" "=" "od"), then
// what the completion function offers.

#include "client/bash_completion.h"

#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/subprocess.h"

namespace legd::client {
namespace {

using ::testing::ElementsAre;
using ::testing::UnorderedElementsAre;

class BashCompletionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = legd::testing::MakeTempDir();
    CompletionSpec spec;
    spec.commands = {
        {"health", {}}, {"watch", {"scans", "tracks", "target"}}, {"follow", {"on", "off"}}};
    spec.flags = {{"address", true}, {"json", false}, {"frame", true}, {"token_file", true}};
    spec.flag_values = {{"frame", {"sensor", "base", "odom"}}};
    script_ = dir_ + "/legctl.bash";
    std::ofstream(script_) << BashCompletionScript("legctl", spec);
  }
  // What completing the last of `words` offers.
  std::vector<std::string> Complete(const std::vector<std::string>& words) {
    std::vector<std::string> quoted;
    for (const auto& w : words) quoted.push_back(absl::StrCat("'", w, "'"));
    const std::string cmd =
        absl::StrCat("source '", script_, "'; COMP_WORDS=(", absl::StrJoin(quoted, " "),
                     "); COMP_CWORD=", words.size() - 1,
                     "; _legctl_complete; printf '%s\\n' \"${COMPREPLY[@]}\"");
    const auto r = legd::testing::RunCommand({"/bin/bash", "-c", cmd}, dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::vector<std::string> out;
    for (absl::string_view line : absl::StrSplit(r.out, '\n', absl::SkipEmpty()))
      out.emplace_back(line);
    return out;
  }

  std::string dir_, script_;
};

TEST_F(BashCompletionTest, CommandsThenTheirWords) {
  EXPECT_THAT(Complete({"legctl", "wa"}), ElementsAre("watch"));
  EXPECT_THAT(Complete({"legctl", ""}), UnorderedElementsAre("health", "watch", "follow"));
  EXPECT_THAT(Complete({"legctl", "watch", "t"}), UnorderedElementsAre("tracks", "target"));
  EXPECT_THAT(Complete({"legctl", "--json", "follow", ""}), UnorderedElementsAre("on", "off"));
  EXPECT_THAT(Complete({"legctl", "health", ""}), ElementsAre()) << "health takes nothing";
  EXPECT_THAT(Complete({"legctl", "watch", "tracks", ""}), ElementsAre()) << "one word only";
}

TEST_F(BashCompletionTest, FlagsAndTheirValues) {
  EXPECT_THAT(Complete({"legctl", "--j"}), ElementsAre("--json"));
  EXPECT_THAT(Complete({"legctl", "--fr"}), ElementsAre("--frame="));
  EXPECT_THAT(Complete({"legctl", "--frame", "=", "o"}), ElementsAre("odom"));
  EXPECT_THAT(Complete({"legctl", "--frame", "="}), UnorderedElementsAre("sensor", "base", "odom"));
}

// As bash splits at its default COMP_WORDBREAKS ('=' and ':' among them):
// "--address=h:1" is five words. The command is still the first plain word.
TEST_F(BashCompletionTest, TheCommandIsFoundPastFlagValuesHoweverBashSplitsThem) {
  EXPECT_THAT(Complete({"legctl", "--address", "=", "h", ":", "1", "wat"}), ElementsAre("watch"));
  EXPECT_THAT(Complete({"legctl", "--address", "h", ":", "1", "watch", "t"}),
              UnorderedElementsAre("tracks", "target"));
  EXPECT_THAT(Complete({"legctl", "watch", "--json", "t"}),
              UnorderedElementsAre("tracks", "target"))
      << "a flag after the command";
  EXPECT_THAT(Complete({"legctl", "--frame", ""}), UnorderedElementsAre("sensor", "base", "odom"))
      << "a value in the next word";
  EXPECT_THAT(Complete({"legctl", "--address", ""}), ElementsAre())
      << "an address is not a command";
}

// Where COMP_WORDBREAKS lacks '=', "--frame=o" is one word: the values come
// back with the flag before them, as bash replaces the whole word.
TEST_F(BashCompletionTest, AFlagAndItsValueInOneWord) {
  EXPECT_THAT(Complete({"legctl", "--frame=o"}), ElementsAre("--frame=odom"));
}

TEST_F(BashCompletionTest, FileFlagsCompleteFileNamesSpacesAndAll) {
  std::ofstream(dir_ + "/token file.txt") << "x";
  EXPECT_THAT(Complete({"legctl", "--token_file", "=", dir_ + "/tok"}),
              ElementsAre(dir_ + "/token file.txt"));
  EXPECT_THAT(Complete({"legctl", "--token_file", dir_ + "/tok"}),
              ElementsAre(dir_ + "/token file.txt"));
}

}  // namespace
}  // namespace legd::client
