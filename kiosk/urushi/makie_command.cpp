#include "kiosk/urushi/makie_command.h"

#include <cstdio>

namespace urushi::cli {

int run_makie(const std::vector<std::string>&) {
  std::fprintf(stderr, "urushi makie: not built yet\n");
  return 1;
}

}  // namespace urushi::cli
