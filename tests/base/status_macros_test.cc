#include "base/status_macros.h"

#include <memory>
#include <string>

#include "gtest/gtest.h"

namespace legd {
namespace {

absl::Status Step(bool ok, int* calls) {
  ++*calls;
  return ok ? absl::OkStatus() : absl::NotFoundError("step failed");
}

absl::Status TwoSteps(bool first_ok, bool second_ok, int* calls) {
  RETURN_IF_ERROR(Step(first_ok, calls));
  RETURN_IF_ERROR(Step(second_ok, calls));
  return absl::OkStatus();
}

TEST(StatusMacrosTest, ReturnIfErrorStopsAtTheFirstErrorAndEvaluatesOnce) {
  int calls = 0;
  EXPECT_TRUE(TwoSteps(true, true, &calls).ok());
  EXPECT_EQ(calls, 2);
  calls = 0;
  const absl::Status s = TwoSteps(false, true, &calls);
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(s.message(), "step failed");
  EXPECT_EQ(calls, 1) << "the second step must not run";
}

absl::StatusOr<std::unique_ptr<std::string>> Make(bool ok, int* calls) {
  ++*calls;
  if (!ok) return absl::InvalidArgumentError("no string");
  return std::make_unique<std::string>("legd");
}

absl::StatusOr<size_t> LengthOf(bool ok, int* calls) {
  ASSIGN_OR_RETURN(auto s, Make(ok, calls));  // a move-only value
  ASSIGN_OR_RETURN(std::unique_ptr<std::string> t, Make(ok, calls));
  RETURN_IF_ERROR(absl::OkStatus());  // into a StatusOr function too
  return s->size() + t->size();
}

TEST(StatusMacrosTest, AssignOrReturnMovesTheValueOrReturnsTheStatus) {
  int calls = 0;
  auto n = LengthOf(true, &calls);
  ASSERT_TRUE(n.ok()) << n.status();
  EXPECT_EQ(*n, 8u);
  EXPECT_EQ(calls, 2);
  calls = 0;
  n = LengthOf(false, &calls);
  EXPECT_EQ(n.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(n.status().message(), "no string");
  EXPECT_EQ(calls, 1);
}

absl::Status AssignToExisting(int* out) {
  int calls = 0;
  std::unique_ptr<std::string> s;
  ASSIGN_OR_RETURN(s, Make(true, &calls));
  *out = static_cast<int>(s->size());
  return absl::OkStatus();
}

TEST(StatusMacrosTest, AssignOrReturnAssignsToAnExistingVariable) {
  int out = 0;
  ASSERT_TRUE(AssignToExisting(&out).ok());
  EXPECT_EQ(out, 4);
}

}  // namespace
}  // namespace legd
