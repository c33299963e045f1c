#include "core/base/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace urushi {
namespace {

std::filesystem::path temporary_beside(const std::filesystem::path& destination) {
  static std::atomic<unsigned> counter{0};
  std::string name(".");
  name.append(destination.filename().string());
  name.append(".tmp.").append(std::to_string(::getpid()));
  name.append(".").append(std::to_string(counter.fetch_add(1)));
  return destination.parent_path() / name;
}

}  // namespace

AtomicPath::AtomicPath(std::filesystem::path destination)
    : destination_(std::move(destination)), temporary_(temporary_beside(destination_)) {}

AtomicPath::~AtomicPath() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

Status AtomicPath::commit() {
  std::error_code ec;
  std::filesystem::rename(temporary_, destination_, ec);
  if (ec) return error_at(destination_.string(), "cannot replace file: " + ec.message());
  committed_ = true;
  return {};
}

Status write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes) {
  AtomicPath target(path);
  std::FILE* file = std::fopen(target.temporary().c_str(), "wb");
  if (!file) return error_at(path.string(), std::string("cannot create file: ") + std::strerror(errno));
  bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  written = (std::fflush(file) == 0) && written;
  int saved_errno = errno;
  written = (std::fclose(file) == 0) && written;
  if (!written) return error_at(path.string(), std::string("cannot write file: ") + std::strerror(saved_errno));
  return target.commit();
}

}  // namespace urushi
