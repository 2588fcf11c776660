#include "server/recording/protobuf_schema.h"

#include <set>

#include "google/protobuf/descriptor.pb.h"

namespace legd::recording {
namespace {

void AddWithDependencies(const google::protobuf::FileDescriptor* file, std::set<std::string>* added,
                         google::protobuf::FileDescriptorSet* set) {
  if (!added->insert(file->name()).second) return;
  for (int i = 0; i < file->dependency_count(); ++i)
    AddWithDependencies(file->dependency(i), added, set);
  file->CopyTo(set->add_file());
}

}  // namespace

std::string FileDescriptorSetOf(const google::protobuf::Descriptor* type) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> added;
  AddWithDependencies(type->file(), &added, &set);
  return set.SerializeAsString();
}

}  // namespace legd::recording
