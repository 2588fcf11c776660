#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace legd::testing {

struct HttpResponse {
  long status = 0;
  std::string headers;  // the raw header block, one "Name: value" per line
  std::string body;
};

// One HTTP request with libcurl. `headers` are "Name: value" lines, added
// to or replacing curl's own ("Host: x" sends x, "Host:" sends none).
// UNAVAILABLE when no reply came within `timeout`.
absl::StatusOr<HttpResponse> HttpRequest(const std::string& method, const std::string& url,
                                         const std::vector<std::string>& headers = {},
                                         const std::string& body = "",
                                         absl::Duration timeout = absl::Seconds(10));

}  // namespace legd::testing
