#include "server/recording/mcap_file_sink.h"

#include <errno.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstring>

#include "absl/strings/str_cat.h"

namespace legd::recording {
namespace {

absl::Status WriteError(const std::string& path, int err) {
  const std::string what = absl::StrCat("writing ", path, ": ", std::strerror(err));
  if (err == ENOSPC || err == EDQUOT || err == EFBIG) return absl::ResourceExhaustedError(what);
  return absl::InternalError(what);
}

}  // namespace

McapFileSink::~McapFileSink() { end(); }

absl::Status McapFileSink::Open(const std::string& path) {
  end();
  path_ = path;
  size_ = 0;
  status_ = absl::OkStatus();
  // Never over another file: a recording is not lost to a repeated path.
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EEXIST) {
      status_ = absl::AlreadyExistsError(
          absl::StrCat(path, " exists: legd does not overwrite a recording (choose another path)"));
      return status_;
    }
    status_ = absl::Status(err == ENOENT || err == ENOTDIR ? absl::StatusCode::kNotFound
                           : err == EACCES || err == EPERM ? absl::StatusCode::kPermissionDenied
                                                           : absl::StatusCode::kInternal,
                           absl::StrCat("cannot create ", path, ": ", std::strerror(err)));
  }
  return status_;
}

void McapFileSink::handleWrite(const std::byte* data, uint64_t size) {
  // The writer's view of the file grows even when the disk refuses bytes,
  // so its offsets stay consistent; what is on disk ends at the failure.
  size_ += size;
  if (fd_ < 0 || !status_.ok()) return;
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      status_ = WriteError(path_, errno);
      return;
    }
    data += n;
    size -= static_cast<uint64_t>(n);
  }
}

void McapFileSink::end() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

}  // namespace legd::recording
