// The lines of a text file held in memory, for every line-oriented format (OBJ, BRDF tables, HDR responses,
// input recordings): LF or CRLF endings, the last line with or without its end, and the position of the line
// last read, so that a problem is reported as "file:line: problem" (FileLoc).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "core/base/file_loc.h"

namespace urushi {

class LineReader {
 public:
  LineReader(std::string_view text, std::string file) : text_(text), where_{std::move(file), 0, 0} {}

  // The next line without its end ('\n' or "\r\n"); false at the end of the text.
  bool next(std::string_view& line) {
    if (at_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', at_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(at_, end - at_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    at_ = end + 1;
    ++where_.line;
    return true;
  }

  // The line last read (line 0 before the first).
  const FileLoc& where() const { return where_; }
  int line_number() const { return where_.line; }

  // "file:line: problem" for the line last read.
  Error error(const std::string& problem) const { return error_at(where_, problem); }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
  FileLoc where_;
};

}  // namespace urushi
