// Files that are not files, made by a test in its own folder: a FIFO (mkfifo) and a character device with the
// numbers of /dev/null (1, 3). Readers must refuse both without blocking, and writers must refuse to replace
// them; a test checks afterwards that each is still what it was. Making a device node needs root (CAP_MKNOD);
// without it make_null_device returns false and the test skips, saying why. /dev itself is never touched.
#pragma once

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>

#include <filesystem>

namespace urushi::testing {

inline bool make_fifo(const std::filesystem::path& path) {
  return ::mkfifo(path.c_str(), 0666) == 0;
}

inline bool make_null_device(const std::filesystem::path& path) {
  return ::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0;
}

inline bool is_fifo(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::symlink_status(path, ec).type() == std::filesystem::file_type::fifo;
}

inline bool is_char_device(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::symlink_status(path, ec).type() == std::filesystem::file_type::character;
}

}  // namespace urushi::testing
