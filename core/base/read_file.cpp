#include "core/base/read_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>

namespace urushi {
namespace {

namespace fs = std::filesystem;

std::string too_large(std::uintmax_t size, std::uintmax_t max_bytes, std::string_view what) {
  return "too large for " + std::string(what) + " (" + std::to_string(size) + " bytes, at most " +
         std::to_string(max_bytes) + ")";
}

// Appends to `out` until the end of the file or until more than `max_bytes` are held.
template <class Bytes>
Status read_all(std::FILE* file, const fs::path& path, std::uintmax_t max_bytes, Bytes& out) {
  char buffer[1 << 16];
  std::size_t n;
  while (out.size() <= max_bytes && (n = std::fread(buffer, 1, sizeof buffer, file)) > 0) {
    const auto* first = reinterpret_cast<const typename Bytes::value_type*>(buffer);
    out.insert(out.end(), first, first + n);
  }
  if (std::ferror(file)) return error_at(path.string(), "read error");
  return {};
}

template <class Bytes>
Result<Bytes> read_checked(const fs::path& path, std::uintmax_t max_bytes, std::string_view what) {
  const std::string where = path.string();
  if (Status s = check_input_file(path); !s) return s.error();
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return error_at(where, "cannot read its size");
  if (size > max_bytes) return error_at(where, too_large(size, max_bytes, what));
  Result<InputFile> file = open_input_file(path);
  if (!file) return file.error();
  Bytes bytes;
  bytes.reserve(static_cast<std::size_t>(size));
  if (Status s = read_all(file->get(), path, max_bytes, bytes); !s) return s.error();
  if (bytes.size() > max_bytes)  // the file grew while it was read
    return error_at(where, "grew past the limit for " + std::string(what) + " while it was read (at most " +
                               std::to_string(max_bytes) + " bytes)");
  return bytes;
}

}  // namespace

Result<InputFile> open_input_file(const fs::path& path) {
  // Looked at before the open too: opening some devices is itself an action (a tape rewinds, a modem hangs up).
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) return error_at(path.string(), "not a regular file");
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer, forever if none comes.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return error_at(path.string(), std::string("cannot open: ") + std::strerror(errno));
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return error_at(path.string(), "not a regular file");
  }
  // Reads of a regular file never wait; the flag is cleared so that stdio sees an ordinary descriptor.
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  InputFile file(::fdopen(fd, "rb"));
  if (!file) {
    const int saved_errno = errno;
    ::close(fd);
    return error_at(path.string(), std::string("cannot open: ") + std::strerror(saved_errno));
  }
  return file;
}

Status check_input_file(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) return error_at(path.string(), "no such file");
  if (ec) return error_at(path.string(), "cannot open: " + ec.message());
  if (!fs::is_regular_file(status)) return error_at(path.string(), "not a regular file");
  return {};
}

Result<std::string> read_input_text(const fs::path& path, std::uintmax_t max_bytes, std::string_view what) {
  return read_checked<std::string>(path, max_bytes, what);
}

Result<std::vector<std::byte>> read_input_bytes(const fs::path& path, std::uintmax_t max_bytes, std::string_view what) {
  return read_checked<std::vector<std::byte>>(path, max_bytes, what);
}

Result<std::vector<std::byte>> read_input_prefix(const fs::path& path, std::size_t count) {
  if (Status s = check_input_file(path); !s) return s.error();
  Result<InputFile> file = open_input_file(path);
  if (!file) return file.error();
  std::vector<std::byte> head(count);
  const std::size_t n = std::fread(head.data(), 1, count, file->get());
  if (std::ferror(file->get())) return error_at(path.string(), "read error");
  head.resize(n);
  return head;
}

Result<std::vector<std::byte>> read_file(const fs::path& path) {
  Result<InputFile> file = open_input_file(path);
  if (!file) return file.error();
  std::vector<std::byte> bytes;
  if (Status s = read_all(file->get(), path, kAnyFileSize, bytes); !s) return s.error();
  return bytes;
}

}  // namespace urushi
