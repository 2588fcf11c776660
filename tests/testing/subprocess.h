#pragma once

#include <optional>
#include <string>
#include <vector>

#include "absl/time/time.h"

namespace legd::testing {

// Runs real binaries for integration tests: bounded in time, output captured
// to files in a temp dir, and killed on destruction so a failed test never
// leaves a daemon behind.
class Subprocess {
 public:
  // Starts argv[0] with the given arguments; stdout/stderr go to files in
  // `work_dir`. `env` ("NAME=VALUE") is added to this process's environment.
  Subprocess(const std::vector<std::string>& argv, const std::string& work_dir,
             const std::vector<std::string>& env = {});
  ~Subprocess();
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  bool started() const { return pid_ > 0; }
  int pid() const { return pid_; }
  void Signal(int sig);

  // The exit code (128 + signal when killed by one), or nullopt on timeout.
  std::optional<int> Wait(absl::Duration timeout);
  bool Running();

  std::string Stdout() const;
  std::string Stderr() const;

 private:
  int pid_ = -1;
  std::optional<int> exit_code_;
  std::string stdout_path_;
  std::string stderr_path_;
};

struct CommandResult {
  int exit_code = -1;  // -1 when it timed out and was killed
  std::string out;
  std::string err;
};

// Runs a command to completion (killed after `timeout`), with `env`
// ("NAME=VALUE") added to this process's environment.
CommandResult RunCommand(const std::vector<std::string>& argv, const std::string& work_dir,
                         absl::Duration timeout = absl::Seconds(30),
                         const std::vector<std::string>& env = {});

// A fresh directory under TEST_TMPDIR or /tmp, removed by the caller's fixture.
std::string MakeTempDir();

// Reads a whole file; empty when missing.
std::string ReadFile(const std::string& path);

// Path of a built binary (from LEGD_BIN_DIR, set by CTest).
std::string BinaryPath(const std::string& name);

// The project source root (LEGD_SOURCE_DIR, set by CTest).
std::string SourceDir();

// The shared test data (LEGD_DATA_DIR, set by CTest; ../shared/data when
// run by hand from the project root).
std::string DataDir();

}  // namespace legd::testing
