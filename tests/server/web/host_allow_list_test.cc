#include "server/web/host_allow_list.h"

#include "gtest/gtest.h"

namespace legd::web {
namespace {

TEST(HostAllowListTest, LocalhostAndIpLiteralsOnAnyPort) {
  const HostAllowList list;
  for (const char* h : {"localhost", "LocalHost:8080", "127.0.0.1", "127.0.0.1:9000", "[::1]",
                        "[::1]:8080", "10.0.0.5:8080", "[fe80::1]:80"}) {
    EXPECT_TRUE(list.Allows(h)) << h;
  }
}

TEST(HostAllowListTest, RefusesOtherNamesAndNoHost) {
  const HostAllowList list;
  // The rebinding case: a name of the attacker's that resolves to loopback.
  for (const char* h : {"evil.example", "evil.example:8080", "localhost.evil.example",
                        "127.0.0.1.evil.example", "", "127.1", "[::1", "localhost:8080 "}) {
    EXPECT_FALSE(list.Allows(h)) << "'" << h << "'";
  }
  EXPECT_FALSE(list.Allows(nullptr));
}

TEST(HostAllowListTest, ListedNamesWithOrWithoutAPort) {
  auto list = HostAllowList::Create({"Robot.local", "legd.lab.example:8080"});
  ASSERT_TRUE(list.ok()) << list.status();
  EXPECT_TRUE(list->Allows("robot.local"));
  EXPECT_TRUE(list->Allows("ROBOT.LOCAL:443"));
  EXPECT_TRUE(list->Allows("legd.lab.example:8080"));
  EXPECT_FALSE(list->Allows("legd.lab.example:8081"));
  EXPECT_FALSE(list->Allows("legd.lab.example"));
  EXPECT_FALSE(list->Allows("other.local"));
}

TEST(HostAllowListTest, RefusesBadEntries) {
  auto list = HostAllowList::Create({"robot.local", "http://robot.local"});
  ASSERT_FALSE(list.ok());
  EXPECT_NE(list.status().message().find("http://robot.local"), std::string::npos) << list.status();
}

}  // namespace
}  // namespace legd::web
