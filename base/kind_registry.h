#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace legd {

// Named kinds, each with the form it is written in (for messages) and a
// factory: what the source and motor registries share.
template <typename Factory>
class KindRegistry {
 public:
  // ALREADY_EXISTS for a name registered twice (a programming error).
  absl::Status Register(const std::string& name, std::string form, Factory factory) {
    if (!kinds_.emplace(name, Kind{std::move(form), std::move(factory)}).second) {
      return absl::AlreadyExistsError(absl::StrCat("kind '", name, "' registered twice"));
    }
    return absl::OkStatus();
  }
  // Null for an unknown name.
  const Factory* Find(const std::string& name) const {
    const auto it = kinds_.find(name);
    return it == kinds_.end() ? nullptr : &it->second.factory;
  }
  // The registered forms, by name.
  std::vector<std::string> Forms() const {
    std::vector<std::string> out;
    for (const auto& [name, kind] : kinds_) out.push_back(kind.form);
    return out;
  }

 private:
  struct Kind {
    std::string form;
    Factory factory;
  };
  std::map<std::string, Kind> kinds_;
};

}  // namespace legd
