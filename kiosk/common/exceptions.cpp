#include "kiosk/common/exceptions.h"

#include <cstdio>
#include <exception>
#include <new>

#include "core/base/quote.h"

namespace urushi::cli {

std::string current_exception_problem() {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    return "not enough memory (std::bad_alloc)";
  } catch (const std::exception& e) {
    return "unexpected error (" + printable_message(e.what(), 200) + ")";
  } catch (...) {
    return "unexpected exception";
  }
}

int report_exception(const std::string& program) noexcept {
  // Building the message can itself run out of memory; then a fixed line is all there is.
  try {
    std::fprintf(stderr, "%s\n", printable_message(error_at(program, current_exception_problem()).message).c_str());
  } catch (...) {
    std::fputs("urushi: not enough memory to report an error\n", stderr);
  }
  return 1;
}

}  // namespace urushi::cli
