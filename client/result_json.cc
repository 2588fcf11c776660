#include "client/result_json.h"

namespace legd::client {

std::string ResultJson(const nlohmann::ordered_json& fields) {
  return fields.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string ErrorJson(const absl::Status& status) {
  return ResultJson({{"error",
                      {{"code", absl::StatusCodeToString(status.code())}, {"message", std::string(status.message())}}}});
}

}  // namespace legd::client
