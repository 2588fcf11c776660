#pragma once

#include <string>
#include <utility>
#include <vector>

namespace legd::client {

// What a shell may complete on a legctl command line.
struct CompletionSpec {
  // Each command with the words that may follow it (empty: none).
  std::vector<std::pair<std::string, std::vector<std::string>>> commands;
  // Flags without the dashes; those that take a value are followed by "="
  // on completion, and those named *_file complete file names.
  std::vector<std::pair<std::string, bool>> flags;  // name, takes a value
  // The values a flag takes, where they are few.
  std::vector<std::pair<std::string, std::vector<std::string>>> flag_values;
};

// A bash completion script for `program` (`source <(legctl completion
// bash)`, or install it as /usr/share/bash-completion/completions/legctl).
// It defines _legctl_complete and registers it with `complete -F`.
std::string BashCompletionScript(const std::string& program, const CompletionSpec& spec);

}  // namespace legd::client
