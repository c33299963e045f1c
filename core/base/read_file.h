// Reading an input file whole. urushi's inputs are small enough to hold in memory (a page of settings, a photo,
// a table), and a parser working on bytes of known length finds truncation at the exact byte instead of through
// a stdio error. read_input_text and read_input_bytes look at the path before anything reads it, so the common
// mistakes come back in plain words naming the path: "no such file"; "not a regular file" (a directory, a
// device, or a pipe, which would block the reader); and, for formats that are a page of settings, "too large
// for an exhibit file (N bytes, at most M)" -- a gigabyte exhibit is a wrong path, and reading it would stall
// the kiosk. The cap is checked against the size before reading and again while reading, so a file that grows
// in between is refused too. check_input_file is the look alone, for readers that stream a file (image
// headers); read_file has no cap and says a missing file as the system does ("cannot open: No such file or
// directory"), for readers that word their own failures. Whatever the entry, the file is opened without
// waiting and looked at again through the open descriptor, so a FIFO or a device, also one that appears between
// a look and the open, is refused ("not a regular file") instead of blocking the reader; open_input_file is that
// open alone, for readers that stream with stdio (OBJ meshes, a JPEG's EXIF).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/result.h"

namespace urushi {

// For formats with no size limit of their own (images, tables).
inline constexpr std::uintmax_t kAnyFileSize = std::numeric_limits<std::uintmax_t>::max();

// `path` whole, after the checks above; `what` names the format in the too-large message ("an exhibit file").
// Other failures: "cannot open: <reason>", "read error".
Result<std::string> read_input_text(const std::filesystem::path& path, std::uintmax_t max_bytes, std::string_view what);
Result<std::vector<std::byte>> read_input_bytes(const std::filesystem::path& path, std::uintmax_t max_bytes,
                                                std::string_view what);

// The checks alone, for readers that stream a file instead of holding it ("no such file", "not a regular file",
// "cannot open: <reason>" when the path cannot be looked at).
Status check_input_file(const std::filesystem::path& path);

struct CloseInputFile {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using InputFile = std::unique_ptr<std::FILE, CloseInputFile>;

// `path` opened for reading: "cannot open: <reason>" (a missing file too), "not a regular file".
Result<InputFile> open_input_file(const std::filesystem::path& path);

// At most `count` bytes from the start of the file, after the same checks (a file's head has no cap).
Result<std::vector<std::byte>> read_input_prefix(const std::filesystem::path& path, std::size_t count);

// A whole file with no checks beyond open_input_file's: "cannot open: <reason>", "not a regular file", "read error".
Result<std::vector<std::byte>> read_file(const std::filesystem::path& path);

}  // namespace urushi
