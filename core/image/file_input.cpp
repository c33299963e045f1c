#include "core/image/file_input.h"

#include <cctype>
#include <system_error>

#include "core/base/read_file.h"

namespace urushi {
namespace {

// A folder given for an image is a common slip (the folder of the shots instead of one of them): said so in
// words, before core/base's "not a regular file".
Status check_not_directory(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return error_at(path.string(), "is a directory, not an image file");
  return {};
}

}  // namespace

Result<std::vector<std::byte>> read_input_file(const std::filesystem::path& path) {
  if (Status s = check_not_directory(path); !s) return s.error();
  auto bytes = read_input_bytes(path, kAnyFileSize, "an image file");
  if (bytes && bytes->empty()) return error_at(path.string(), "empty file (0 bytes)");
  return bytes;
}

Result<std::vector<std::byte>> read_input_head(const std::filesystem::path& path, std::size_t count) {
  if (Status s = check_not_directory(path); !s) return s.error();
  auto head = read_input_prefix(path, count);
  if (head && head->empty()) return error_at(path.string(), "empty file (0 bytes)");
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
