#include "kiosk/urushi/capture_command.h"

#include "kiosk/urushi/args.h"

namespace urushi::cli {

int run_capture(const std::vector<std::string>&) { return fail(Error{"urushi capture: not built yet"}); }

}  // namespace urushi::cli
