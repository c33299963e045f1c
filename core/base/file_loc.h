// Where in a file something is, for the one line a user reads (after pbrt-v4's FileLoc): every reader of a
// text format reports its problems through this type and error_at(FileLoc, …), so "file:line:column:" is
// formatted in one place. Line and column count from 1; 0 means "not known" and is left out.
#pragma once

#include <string>

#include "core/base/result.h"

namespace urushi {

struct FileLoc {
  std::string file;  // as the user named it; may be empty (text that came from no file)
  int line = 0;
  int column = 0;

  // "file:line:column", "file:line" or "file", by what is known.
  std::string text() const {
    std::string s = file;
    if (line > 0) s.append(":").append(std::to_string(line));  // append, not + : GCC 12's false -Wrestrict
    if (line > 0 && column > 0) s.append(":").append(std::to_string(column));
    return s;
  }
};

// "file:line:column: problem".
inline Error error_at(const FileLoc& where, const std::string& problem) {
  return error_at(where.text(), problem);
}

}  // namespace urushi
