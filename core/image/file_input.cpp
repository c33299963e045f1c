#include "core/image/file_input.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "core/base/atomic_file.h"

namespace urushi {
namespace {

// Why `path` cannot be read as an image, or an empty string if it looks like a regular file.
std::string unreadable_reason(const std::filesystem::path& path) {
  std::error_code ec;
  auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) return "no such file";
  if (ec) return "cannot open: " + ec.message();
  if (std::filesystem::is_directory(status)) return "is a directory, not an image file";
  if (!std::filesystem::is_regular_file(status)) return "not a regular file";
  return {};
}

}  // namespace

Result<std::vector<std::byte>> read_input_file(const std::filesystem::path& path) {
  if (auto reason = unreadable_reason(path); !reason.empty()) return error_at(path.string(), reason);
  auto bytes = read_file(path);
  if (!bytes.ok()) return bytes.error();
  if (bytes->empty()) return error_at(path.string(), "empty file (0 bytes)");
  return bytes;
}

Result<std::vector<std::byte>> read_input_head(const std::filesystem::path& path, std::size_t count) {
  if (auto reason = unreadable_reason(path); !reason.empty()) return error_at(path.string(), reason);
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return error_at(path.string(), std::string("cannot open: ") + std::strerror(errno));
  std::vector<std::byte> head(count);
  std::size_t n = std::fread(head.data(), 1, count, file);
  bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) return error_at(path.string(), "read error");
  if (n == 0) return error_at(path.string(), "empty file (0 bytes)");
  head.resize(n);
  return head;
}

std::string one_line(std::string_view message) {
  std::string out;
  out.reserve(message.size());
  bool pending_space = false;
  for (char c : message) {
    if (std::isspace(static_cast<unsigned char>(c)) || std::iscntrl(static_cast<unsigned char>(c))) {
      pending_space = !out.empty();
      continue;
    }
    if (pending_space) out.push_back(' ');
    pending_space = false;
    out.push_back(c);
  }
  return out.empty() ? std::string("unknown error") : out;
}

}  // namespace urushi
