#include "proto/oneof_copy.h"

#include "absl/strings/str_cat.h"

namespace legd {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::OneofDescriptor;

namespace {

const OneofDescriptor* Oneof(const Descriptor& d, const std::string& name) {
  return d.FindOneofByName(name);
}

}  // namespace

absl::Status CopyOneof(const google::protobuf::Message& from, const std::string& oneof,
                       google::protobuf::Message* to) {
  const OneofDescriptor* src = Oneof(*from.GetDescriptor(), oneof);
  const OneofDescriptor* dst = Oneof(*to->GetDescriptor(), oneof);
  if (src == nullptr || dst == nullptr) {
    return absl::InternalError(absl::StrCat("no oneof '", oneof, "' in ",
                                            from.GetDescriptor()->full_name(), " or ",
                                            to->GetDescriptor()->full_name()));
  }
  to->GetReflection()->ClearOneof(to, dst);
  const FieldDescriptor* f = from.GetReflection()->GetOneofFieldDescriptor(from, src);
  if (f == nullptr) return absl::OkStatus();
  const FieldDescriptor* t = to->GetDescriptor()->FindFieldByNumber(f->number());
  if (t == nullptr || t->containing_oneof() != dst || t->message_type() != f->message_type()) {
    return absl::InternalError(absl::StrCat(to->GetDescriptor()->full_name(), ".", oneof,
                                            " has no member ", f->name(), " = ", f->number()));
  }
  to->GetReflection()->MutableMessage(to, t)->CopyFrom(from.GetReflection()->GetMessage(from, f));
  return absl::OkStatus();
}

absl::Status SameOneof(const Descriptor& a, const Descriptor& b, const std::string& oneof) {
  const OneofDescriptor* x = Oneof(a, oneof);
  const OneofDescriptor* y = Oneof(b, oneof);
  if (x == nullptr || y == nullptr)
    return absl::InternalError(absl::StrCat("no oneof '", oneof, "'"));
  if (x->field_count() != y->field_count()) {
    return absl::InternalError(absl::StrCat(a.full_name(), ".", oneof, " has ", x->field_count(),
                                            " members, ", b.full_name(), ".", oneof, " ",
                                            y->field_count()));
  }
  for (int i = 0; i < x->field_count(); ++i) {
    const FieldDescriptor* f = x->field(i);
    const FieldDescriptor* g = b.FindFieldByNumber(f->number());
    if (g == nullptr || g->containing_oneof() != y || g->name() != f->name() ||
        g->message_type() != f->message_type()) {
      return absl::InternalError(
          absl::StrCat(b.full_name(), ".", oneof, " lacks ", f->name(), " = ", f->number()));
    }
  }
  return absl::OkStatus();
}

}  // namespace legd
