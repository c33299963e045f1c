// Outputs are never half-written: a file is written under a temporary name beside its destination and renamed
// over it only once complete, so a crash, a full disk or a bad input leaves either the old file or none.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <vector>

#include "core/base/result.h"

namespace urushi {

// A temporary path in the destination's folder; commit() renames it onto the destination, and the destructor
// removes it if commit() was never reached. For libraries (OpenEXR) that insist on writing a path themselves.
class AtomicPath {
 public:
  explicit AtomicPath(std::filesystem::path destination);
  ~AtomicPath();
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& destination() const { return destination_; }
  Status commit();

 private:
  std::filesystem::path destination_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

// Writes bytes to `path` atomically (temporary file, flush, rename).
Status write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes);

}  // namespace urushi
