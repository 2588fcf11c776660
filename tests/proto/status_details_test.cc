#include "proto/status_details.h"

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "gtest/gtest.h"
#include "proto/grpc_status.h"

namespace legd {
namespace {

TEST(StatusDetailsTest, AReasonTravelsInTheTrailersGoogleRpcStatus) {
  const absl::Status s = WithReason(absl::NotFoundError("no confirmed person with track id 7"),
                                    kReasonTrackNotFound, {{"track_id", "7"}});
  EXPECT_EQ(ReasonOf(s), "TRACK_NOT_FOUND");
  const grpc::Status g = ToGrpcStatus(s);
  EXPECT_EQ(g.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(g.error_message(), "no confirmed person with track id 7");
  // What any gRPC client's status library reads: google.rpc.Status with an
  // ErrorInfo among its details.
  google::rpc::Status rich;
  ASSERT_TRUE(rich.ParseFromString(g.error_details()));
  EXPECT_EQ(rich.code(), 5);
  EXPECT_EQ(rich.message(), g.error_message());
  ASSERT_EQ(rich.details_size(), 1);
  google::rpc::ErrorInfo info;
  ASSERT_TRUE(rich.details(0).UnpackTo(&info));
  EXPECT_EQ(info.reason(), "TRACK_NOT_FOUND");
  EXPECT_EQ(info.domain(), "legd.io");
  EXPECT_EQ(info.metadata().at("track_id"), "7");
  // And back, as legctl and the client library read it.
  const absl::Status back = FromGrpcStatus(g);
  EXPECT_EQ(back.code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(ReasonOf(back), "TRACK_NOT_FOUND");
}

TEST(StatusDetailsTest, AFieldErrorNamesTheFieldInABadRequest) {
  const absl::Status s = FieldError("max_rate_hz", "max_rate_hz must be in [0, 1000] Hz, got -1");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ReasonOf(s), "INVALID_FIELD");
  const auto violations = FieldViolationsOf(FromGrpcStatus(ToGrpcStatus(s)));
  ASSERT_EQ(violations.size(), 1u);
  EXPECT_EQ(violations[0].first, "max_rate_hz");
  EXPECT_EQ(violations[0].second, "max_rate_hz must be in [0, 1000] Hz, got -1");
  google::rpc::Status rich;
  ASSERT_TRUE(rich.ParseFromString(ToGrpcStatus(s).error_details()));
  bool bad_request = false;
  for (const auto& any : rich.details()) {
    google::rpc::BadRequest b;
    if (any.UnpackTo(&b))
      bad_request =
          b.field_violations_size() == 1 && b.field_violations(0).field() == "max_rate_hz";
  }
  EXPECT_TRUE(bad_request);
}

TEST(StatusDetailsTest, PlainErrorsAndOkCarryNoDetails) {
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
  EXPECT_TRUE(WithReason(absl::OkStatus(), kReasonFeederBusy).ok());
  const grpc::Status g = ToGrpcStatus(absl::UnavailableError("legd is shutting down"));
  EXPECT_EQ(g.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_TRUE(g.error_details().empty());
  EXPECT_EQ(ReasonOf(FromGrpcStatus(g)), "");
  EXPECT_TRUE(FieldViolationsOf(FromGrpcStatus(g)).empty());
  // A trailer that is not a google.rpc.Status is ignored, not fatal.
  EXPECT_EQ(ReasonOf(FromGrpcStatus(grpc::Status(grpc::StatusCode::INTERNAL, "x", "\xff\xff"))),
            "");
}

TEST(StatusDetailsTest, ANewReasonReplacesTheOld) {
  const absl::Status s = WithReason(
      WithReason(absl::PermissionDeniedError("x"), kReasonTokenMissing), kReasonLoopbackOnly);
  EXPECT_EQ(ReasonOf(s), "LOOPBACK_ONLY");
}

}  // namespace
}  // namespace legd
