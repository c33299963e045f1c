// `urushi capture`: list cameras and their formats, and take exposure brackets of the item and of each colour
// sample (issue 6, paper §4.1), every shot saved as it arrives; optionally merge and decompose straight away.
// Errors are one line on stderr and a non-zero exit; the shots already taken stay on disk.
#pragma once

#include <string>
#include <vector>

namespace urushi::cli {

// `argv` is what follows "urushi capture". Returns the process exit code.
int run_capture(const std::vector<std::string>& argv);

}  // namespace urushi::cli
