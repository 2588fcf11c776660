#include "server/web/stream_tickets.h"

#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"

namespace legd::web {
namespace {

TEST(StreamTicketsTest, ATicketOpensOnce) {
  testing::FakeClock clock;
  StreamTickets tickets(&clock, 4, absl::Seconds(10));
  auto t = tickets.Issue();
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->size(), 32u);
  EXPECT_TRUE(tickets.Redeem(*t));
  EXPECT_FALSE(tickets.Redeem(*t));
}

TEST(StreamTicketsTest, RefusesWhatWasNeverIssued) {
  testing::FakeClock clock;
  StreamTickets tickets(&clock, 4, absl::Seconds(10));
  const std::string t = *tickets.Issue();
  EXPECT_FALSE(tickets.Redeem(""));
  EXPECT_FALSE(tickets.Redeem(t.substr(0, 31)));
  EXPECT_FALSE(tickets.Redeem(t + "0"));
  EXPECT_TRUE(tickets.Redeem(t));
}

TEST(StreamTicketsTest, ExpiresAfterItsLifetime) {
  testing::FakeClock clock;
  StreamTickets tickets(&clock, 4, absl::Seconds(10));
  const std::string early = *tickets.Issue();
  clock.Advance(absl::Seconds(5));
  const std::string late = *tickets.Issue();
  clock.Advance(absl::Seconds(5));
  EXPECT_FALSE(tickets.Redeem(early));
  EXPECT_TRUE(tickets.Redeem(late));
}

TEST(StreamTicketsTest, KeepsAtMostCapacityDroppingTheOldest) {
  testing::FakeClock clock;
  StreamTickets tickets(&clock, 2, absl::Seconds(10));
  const std::string a = *tickets.Issue(), b = *tickets.Issue(), c = *tickets.Issue();
  EXPECT_FALSE(tickets.Redeem(a));
  EXPECT_TRUE(tickets.Redeem(b));
  EXPECT_TRUE(tickets.Redeem(c));
}

TEST(StreamTicketsTest, TicketsDiffer) {
  testing::FakeClock clock;
  StreamTickets tickets(&clock, 4, absl::Seconds(10));
  EXPECT_NE(*tickets.Issue(), *tickets.Issue());
}

}  // namespace
}  // namespace legd::web
