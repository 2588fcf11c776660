#include "proto/status_details.h"

#include <utility>

#include "absl/strings/cord.h"
#include "absl/types/optional.h"
#include "google/rpc/error_details.pb.h"

namespace legd {
namespace {

constexpr char kTypePrefix[] = "type.googleapis.com/";

template <typename Msg>
std::string UrlOf() {
  return std::string(kTypePrefix) + Msg::descriptor()->full_name();
}

template <typename Msg>
absl::optional<Msg> PayloadOf(const absl::Status& s) {
  absl::optional<absl::Cord> bytes = s.GetPayload(UrlOf<Msg>());
  if (!bytes) return absl::nullopt;
  Msg m;
  if (!m.ParseFromString(std::string(*bytes))) return absl::nullopt;
  return m;
}

template <typename Msg>
void SetPayload(absl::Status* s, const Msg& m) {
  s->SetPayload(UrlOf<Msg>(), absl::Cord(m.SerializeAsString()));
}

}  // namespace

absl::Status WithReason(absl::Status s, absl::string_view reason,
                        const std::map<std::string, std::string>& metadata) {
  if (s.ok()) return s;
  google::rpc::ErrorInfo info;
  info.set_reason(std::string(reason));
  info.set_domain(kErrorDomain);
  for (const auto& [k, v] : metadata) (*info.mutable_metadata())[k] = v;
  SetPayload(&s, info);
  return s;
}

absl::Status FieldError(absl::string_view field, absl::string_view message) {
  absl::Status s = absl::InvalidArgumentError(message);
  google::rpc::BadRequest bad;
  auto* v = bad.add_field_violations();
  v->set_field(std::string(field));
  v->set_description(std::string(message));
  SetPayload(&s, bad);
  return WithReason(std::move(s), kReasonInvalidField, {{"field", std::string(field)}});
}

std::string ReasonOf(const absl::Status& s) {
  auto info = PayloadOf<google::rpc::ErrorInfo>(s);
  return info ? info->reason() : "";
}

std::vector<std::pair<std::string, std::string>> FieldViolationsOf(const absl::Status& s) {
  std::vector<std::pair<std::string, std::string>> out;
  if (auto bad = PayloadOf<google::rpc::BadRequest>(s)) {
    for (const auto& v : bad->field_violations()) out.emplace_back(v.field(), v.description());
  }
  return out;
}

}  // namespace legd
