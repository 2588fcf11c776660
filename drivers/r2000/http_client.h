#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace legd::r2000 {

struct HttpResponse {
  int status = 0;
  std::string body;
};

// One HTTP GET; the seam between the PFSDP client and the network.
class HttpClientInterface {
 public:
  virtual ~HttpClientInterface() = default;
  // UNAVAILABLE when the host cannot be reached or closes without a reply,
  // DEADLINE_EXCEEDED after `timeout`. Any HTTP status is a response.
  virtual absl::StatusOr<HttpResponse> Get(const std::string& url, absl::Duration timeout) = 0;
};

// libcurl, one easy handle per request: requests come from two threads (the
// session and the watchdog timer) at a few per second, and the sensor closes
// every connection after its reply anyway.
class CurlHttpClient final : public HttpClientInterface {
 public:
  CurlHttpClient();
  absl::StatusOr<HttpResponse> Get(const std::string& url, absl::Duration timeout) override;
};

}  // namespace legd::r2000
