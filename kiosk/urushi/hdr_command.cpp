#include "kiosk/urushi/hdr_command.h"

#include <cstdio>

namespace urushi::cli {

int run_hdr(const std::vector<std::string>&) {
  std::fprintf(stderr, "urushi hdr: not built yet\n");
  return 1;
}

}  // namespace urushi::cli
