// The lines of a text file held in memory, for every line-oriented format (OBJ, BRDF tables, HDR responses,
// input recordings): LF or CRLF endings, the last line with or without its end, and the position of the line
// last read, so that a problem is reported as "file:line: problem" (FileLoc). A reader that streams a large
// file hands over its text in pieces that end at a line end (continue_with); the line count runs on across
// them. What a line means — its words, comments, blank lines — is the format's business; split_words() is the
// piece that several formats share, and quote_token() (core/base/quote.h) shows a word in a message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/base/file_loc.h"
#include "core/base/quote.h"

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

  // The next piece of a text that arrives in pieces, once next() has read all of the one before, which
  // ended with a line end: its first line is numbered on from the last line read.
  void continue_with(std::string_view more) {
    text_ = more;
    at_ = 0;
  }

  // The line last read (line 0 before the first).
  const FileLoc& where() const { return where_; }
  int line_number() const { return where_.line; }

  // "file:line: problem" for the line last read.
  Error error(const std::string& problem) const { return error_at(where_, problem); }
  // "file:line: problem" for another line (one read earlier, whose problem shows only later).
  Error error_on(int line, const std::string& problem) const {
    return error_at(FileLoc{where_.file, line, 0}, problem);
  }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
  FileLoc where_;
};

// The words of a line, separated by runs of spaces and tabs.
inline std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

}  // namespace urushi
