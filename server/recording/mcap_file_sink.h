#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "mcap/writer.hpp"

namespace legd::recording {

// Where the MCAP writer's bytes go: a file written with plain write(2)
// calls, so every completed chunk is in the kernel the moment the writer
// hands it over (a daemon killed with SIGKILL loses only the open chunk),
// and a failed write (disk full) is kept and reported instead of ignored,
// as mcap::FileWriter does. After the first failure nothing more is written.
class McapFileSink final : public mcap::IWritable {
 public:
  McapFileSink() = default;
  ~McapFileSink() override;
  McapFileSink(const McapFileSink&) = delete;
  McapFileSink& operator=(const McapFileSink&) = delete;

  // Creates `path`; ALREADY_EXISTS when it is there (nothing is
  // overwritten). Errors name the path and the reason.
  absl::Status Open(const std::string& path);
  // The first write error, with the path: RESOURCE_EXHAUSTED for a full
  // disk or quota, INTERNAL otherwise; OK while every write succeeded.
  const absl::Status& status() const { return status_; }

  void end() override;
  uint64_t size() const override { return size_; }

 private:
  void handleWrite(const std::byte* data, uint64_t size) override;

  int fd_ = -1;
  std::string path_;
  uint64_t size_ = 0;
  absl::Status status_;
};

}  // namespace legd::recording
