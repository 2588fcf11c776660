#include "client/result_json.h"

#include "proto/status_details.h"

namespace legd::client {

std::string ResultJson(const nlohmann::ordered_json& fields) {
  return fields.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string ErrorJson(const absl::Status& status) {
  nlohmann::ordered_json error = {{"code", absl::StatusCodeToString(status.code())},
                                  {"message", std::string(status.message())}};
  // What scripts branch on: the server's stable reason and the fields it
  // named (google.rpc.ErrorInfo, BadRequest).
  if (const std::string reason = ReasonOf(status); !reason.empty()) error["reason"] = reason;
  const auto violations = FieldViolationsOf(status);
  if (!violations.empty()) {
    auto& list = error["field_violations"] = nlohmann::ordered_json::array();
    for (const auto& [field, description] : violations) {
      list.push_back({{"field", field}, {"description", description}});
    }
  }
  return ResultJson({{"error", error}});
}

}  // namespace legd::client
