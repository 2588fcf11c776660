#include "proto/proto_json.h"

#include "gtest/gtest.h"
#include "legd/v1/following_service.pb.h"
#include "nlohmann/json.hpp"

namespace legd {
namespace {

TEST(ProtoJsonTest, FieldNamesAsWrittenAndEveryScalarPresent) {
  v1::TargetLock lock;
  lock.set_state(v1::LOCK_STATE_LOCKED);
  lock.set_track_id(12);
  const auto j = nlohmann::json::parse(ProtoJson(lock));
  EXPECT_EQ(j["state"], "LOCK_STATE_LOCKED");
  EXPECT_EQ(j["track_id"], "12") << "64-bit integers are strings in proto JSON";
  EXPECT_EQ(j["range_m"], 0) << "a zero is printed";
  EXPECT_EQ(j["following_enabled"], false);
  EXPECT_FALSE(j.contains("trackId")) << "no lowerCamelCase names";
  EXPECT_FALSE(j.contains("last_event")) << "an unset message stays out";
}

}  // namespace
}  // namespace legd
