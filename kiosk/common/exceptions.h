// Where an exception stops in the two programs. urushi's own code returns Errors, but the libraries under it
// throw — std::bad_alloc when a picture or a frame does not fit in memory, OpenEXR's Iex, nlohmann's
// json::exception, std::filesystem_error, std::system_error from starting threads — and an exception that
// leaves main() is an abort with a core dump, not the one line a user is promised. So each program's main()
// runs its command through run_catching(), and the kiosk makes every stage (at start and on each reload)
// through errors_from_exceptions(), which turns the exception into the Error that puts up the error card.
#pragma once

#include <csignal>
#include <string>

#include "core/base/result.h"

namespace urushi::cli {

// The exception being handled, as the problem of a one-line message: "not enough memory (std::bad_alloc)",
// the library's what() flattened to one line, or "unexpected exception". Call it inside a catch block only.
std::string current_exception_problem();

// body()'s Result or Status, or an Error "<where>: <problem>" if it throws.
template <class Body>
auto errors_from_exceptions(const std::string& where, Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (...) {
    return error_at(where, current_exception_problem());
  }
}

// What run_catching does with an exception: the line on stderr, exit code 1. Inside a catch block only.
int report_exception(const std::string& program) noexcept;

// body()'s exit code, or the one line "<program>: <problem>" on stderr and exit code 1 if it throws. SIGXFSZ is
// ignored first: a write past the file size limit (ulimit -f) then fails with EFBIG, which every writer reports
// as "<file>: cannot write file: File too large", instead of the signal killing the program mid-output.
template <class Body>
int run_catching(const std::string& program, Body&& body) noexcept {
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return body();
  } catch (...) {
    return report_exception(program);
  }
}

}  // namespace urushi::cli
