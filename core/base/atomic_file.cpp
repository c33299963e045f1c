#include "core/base/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>
#include <vector>

namespace urushi {
namespace {

namespace fs = std::filesystem;

// Linux's own limit on the links followed in one path lookup (MAXSYMLINKS): past it, open() says ELOOP.
constexpr int kMaxLinks = 40;

fs::path temporary_beside(const fs::path& destination) {
  static std::atomic<unsigned> counter{0};
  std::string name(".");
  name.append(destination.filename().string());
  name.append(".tmp.").append(std::to_string(::getpid()));
  name.append(".").append(std::to_string(counter.fetch_add(1)));
  return destination.parent_path() / name;
}

Error not_replaced(const fs::path& path) {
  return error_at(path.string(), "not a regular file, not replaced");
}

Error cannot_look(const fs::path& path, const std::string& reason) {
  return error_at(path.string(), "cannot look at the destination: " + reason);
}

}  // namespace

Result<fs::path> output_destination(const fs::path& path) {
  fs::path at = path;
  for (int links = 0;; ++links) {
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(at, ec);
    // A missing file, or a path through a component that is not a folder: the open of the temporary says which.
    if (status.type() == fs::file_type::not_found) return at;
    if (ec) return cannot_look(path, ec.message());
    if (status.type() == fs::file_type::regular) return at;
    if (status.type() != fs::file_type::symlink) return not_replaced(path);
    if (links == kMaxLinks) return cannot_look(path, "too many levels of symbolic links");
    const fs::path next = fs::read_symlink(at, ec);
    if (ec) return cannot_look(path, ec.message());
    at = next.is_absolute() ? next : at.parent_path() / next;
  }
}

AtomicPath::AtomicPath(fs::path destination) : destination_(std::move(destination)) {
  Result<fs::path> target = output_destination(destination_);
  target_ = target ? *target : destination_;  // check() says what is wrong with it
  temporary_ = temporary_beside(target_);
}

AtomicPath::~AtomicPath() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
}

Status AtomicPath::check() const {
  Result<fs::path> target = output_destination(destination_);
  if (!target) return target.error();
  return {};
}

Status AtomicPath::commit() {
  // Again, just before the rename: a node made while the temporary was written is not replaced either.
  if (Status s = check(); !s) return s;
  std::error_code ec;
  fs::rename(temporary_, target_, ec);
  if (ec) return error_at(destination_.string(), "cannot replace file: " + ec.message());
  committed_ = true;
  return {};
}

Status write_file_atomically(const fs::path& path, std::span<const std::byte> bytes) {
  AtomicPath target(path);
  if (Status s = target.check(); !s) return s;
  // O_EXCL: the temporary is always a new regular file, never something that appeared at its name.
  const int fd = ::open(target.temporary().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  std::FILE* file = fd < 0 ? nullptr : ::fdopen(fd, "wb");
  if (!file) {
    const int saved_errno = errno;
    if (fd >= 0) ::close(fd);
    return error_at(path.string(), std::string("cannot create file: ") + std::strerror(saved_errno));
  }
  bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  written = (std::fflush(file) == 0) && written;
  int saved_errno = errno;
  written = (std::fclose(file) == 0) && written;
  if (!written) return error_at(path.string(), std::string("cannot write file: ") + std::strerror(saved_errno));
  return target.commit();
}

AtomicFileSet::~AtomicFileSet() = default;  // each uncommitted AtomicPath removes its temporary

Result<fs::path> AtomicFileSet::stage(const fs::path& destination) {
  files_.push_back(std::make_unique<AtomicPath>(destination));
  if (Status s = files_.back()->check(); !s) return s.error();
  return files_.back()->temporary();
}

Status AtomicFileSet::write(const fs::path& destination, const std::function<Status(const fs::path&)>& write) {
  Result<fs::path> temporary = stage(destination);
  if (!temporary) return temporary.error();
  Status s = write(*temporary);
  if (s) return s;
  std::string message = s.error().message;
  const std::string hidden = temporary->string();
  if (message.compare(0, hidden.size(), hidden) == 0) message.replace(0, hidden.size(), destination.string());
  return Error{message};
}

Status AtomicFileSet::commit() {
  for (std::size_t i = 0; i < files_.size(); ++i) {
    Status s = files_[i]->commit();
    if (s) continue;
    for (std::size_t j = 0; j < i; ++j) {
      std::error_code ignored;
      fs::remove(files_[j]->target_, ignored);
    }
    return s;
  }
  return {};
}

}  // namespace urushi
