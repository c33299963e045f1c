// `urushi hdr calibrate|merge`: camera response recovery (Debevec & Malik) and bracket merging to radiance (paper
// §4.1). Errors are one line on stderr, a non-zero exit, and no output file.
#pragma once

#include <string>
#include <vector>

namespace urushi::cli {

// `argv` is what follows "urushi hdr". Returns the process exit code.
int run_hdr(const std::vector<std::string>& argv);

}  // namespace urushi::cli
