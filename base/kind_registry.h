#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace legd {

// Named kinds, each with the form it is written in (for messages), the case
// of its typed options in a config oneof, and its own description `Kind`:
// what the source and motor registries share. Found by name (from a URI)
// or by case (from the typed options).
template <typename Kind, typename Case>
class KindRegistry {
 public:
  // ALREADY_EXISTS for a name or case registered twice, or the oneof's
  // "not set" case `unset` (a programming error); nothing is kept then.
  absl::Status Register(const std::string& name, Case config_case, Case unset, std::string form,
                        Kind kind) {
    if (config_case == unset || by_case_.count(config_case) > 0 || kinds_.count(name) > 0) {
      return absl::AlreadyExistsError(
          absl::StrCat("kind '", name, "' or its config case is registered already"));
    }
    by_case_.emplace(config_case, name);
    kinds_.emplace(name, Entry{std::move(form), std::move(kind)});
    return absl::OkStatus();
  }
  // Null for an unknown name or case.
  const Kind* Find(const std::string& name) const {
    const auto it = kinds_.find(name);
    return it == kinds_.end() ? nullptr : &it->second.kind;
  }
  const Kind* FindCase(Case config_case) const {
    const auto it = by_case_.find(config_case);
    return it == by_case_.end() ? nullptr : Find(it->second);
  }
  // The registered forms, by name.
  std::vector<std::string> Forms() const {
    std::vector<std::string> out;
    for (const auto& [name, entry] : kinds_) out.push_back(entry.form);
    return out;
  }

 private:
  struct Entry {
    std::string form;
    Kind kind;
  };
  std::map<std::string, Entry> kinds_;
  std::map<Case, std::string> by_case_;
};

}  // namespace legd
