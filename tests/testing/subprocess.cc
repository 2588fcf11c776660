#include "tests/testing/subprocess.h"

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace legd::testing {
namespace {

int DecodeWaitStatus(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string EnvOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

}  // namespace

Subprocess::Subprocess(const std::vector<std::string>& argv, const std::string& work_dir,
                       const std::vector<std::string>& env) {
  // Tests start processes from several threads at once.
  static std::atomic<int> counter{0};
  const std::string stem = absl::StrCat(work_dir, "/proc", ++counter);
  stdout_path_ = stem + ".out";
  stderr_path_ = stem + ".err";
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // Built before the fork: after it, in a threaded parent, only
  // async-signal-safe calls are allowed.
  // `env` replaces what this process has under the same names (getenv
  // takes the first of two).
  const auto overridden = [&env](const char* entry) {
    const absl::string_view e(entry);
    for (const auto& x : env) {
      const size_t eq = x.find('=');
      if (eq != std::string::npos && absl::StartsWith(e, absl::string_view(x).substr(0, eq + 1)))
        return true;
    }
    return false;
  };
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) {
    if (!overridden(*e)) envp.push_back(*e);
  }
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // Child: killed if the test dies first (a crashed test must not leave a
    // daemon behind holding ports and CPU); PDEATHSIG follows the forking
    // thread, and every test starts its processes from its main thread.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // it died before prctl
    // Own process group, so a test can signal it alone; no signals
    // blocked (gtest's or ours), output to files.
    setpgid(0, 0);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int out = open(stdout_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(stderr_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, 1);
    dup2(err, 2);
    const int devnull = open("/dev/null", O_RDONLY);
    dup2(devnull, 0);
    execve(args[0], args.data(), envp.data());
    _exit(127);
  }
  pid_ = pid;
}

Subprocess::~Subprocess() {
  if (pid_ > 0 && !exit_code_.has_value()) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

void Subprocess::Signal(int sig) {
  if (pid_ > 0 && !exit_code_.has_value()) kill(pid_, sig);
}

bool Subprocess::Running() {
  if (exit_code_.has_value() || pid_ <= 0) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) {
    exit_code_ = DecodeWaitStatus(status);
    return false;
  }
  return true;
}

std::optional<int> Subprocess::Wait(absl::Duration timeout) {
  const absl::Time deadline = absl::Now() + timeout;
  while (Running()) {
    if (absl::Now() >= deadline) return std::nullopt;
    absl::SleepFor(absl::Milliseconds(5));
  }
  return exit_code_;
}

std::string Subprocess::Stdout() const { return ReadFile(stdout_path_); }
std::string Subprocess::Stderr() const { return ReadFile(stderr_path_); }

CommandResult RunCommand(const std::vector<std::string>& argv, const std::string& work_dir,
                         absl::Duration timeout, const std::vector<std::string>& env) {
  Subprocess p(argv, work_dir, env);
  CommandResult r;
  if (auto code = p.Wait(timeout)) r.exit_code = *code;
  r.out = p.Stdout();
  r.err = p.Stderr();
  return r;
}

std::string MakeTempDir() {
  std::string tmpl = EnvOr("TEST_TMPDIR", EnvOr("TMPDIR", "/tmp")) + "/legd_test_XXXXXX";
  char* dir = mkdtemp(tmpl.data());
  return dir != nullptr ? std::string(dir) : std::string();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string BinaryPath(const std::string& name) {
  return absl::StrCat(EnvOr("LEGD_BIN_DIR", "build/bin"), "/", name);
}

std::string SourceDir() { return EnvOr("LEGD_SOURCE_DIR", "."); }

std::string DataDir() { return EnvOr("LEGD_DATA_DIR", "../shared/data"); }

}  // namespace legd::testing
