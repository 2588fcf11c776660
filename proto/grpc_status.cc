#include "proto/grpc_status.h"

#include <string>

#include "absl/strings/cord.h"
#include "absl/strings/string_view.h"
#include "google/rpc/status.pb.h"

namespace legd {

grpc::Status ToGrpcStatus(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  const auto code = static_cast<grpc::StatusCode>(s.code());
  google::rpc::Status rich;
  rich.set_code(static_cast<int>(s.code()));
  rich.set_message(std::string(s.message()));
  s.ForEachPayload([&rich](absl::string_view url, const absl::Cord& bytes) {
    auto* any = rich.add_details();
    any->set_type_url(std::string(url));
    any->set_value(std::string(bytes));
  });
  if (rich.details_size() == 0) return grpc::Status(code, std::string(s.message()));
  return grpc::Status(code, std::string(s.message()), rich.SerializeAsString());
}

absl::Status FromGrpcStatus(const grpc::Status& s) {
  if (s.ok()) return absl::OkStatus();
  absl::Status out(static_cast<absl::StatusCode>(s.error_code()), s.error_message());
  google::rpc::Status rich;
  if (!s.error_details().empty() && rich.ParseFromString(s.error_details())) {
    for (const auto& any : rich.details()) out.SetPayload(any.type_url(), absl::Cord(any.value()));
  }
  return out;
}

}  // namespace legd
