// `urushi makie`: the decomposition of a makie photo into the RGBA texture (paper §4.2, Eq. 1–4).
// Errors are one line on stderr, a non-zero exit, and no output file.
#pragma once

#include <string>
#include <vector>

namespace urushi::cli {

// `argv` is what follows "urushi makie". Returns the process exit code.
int run_makie(const std::vector<std::string>& argv);

}  // namespace urushi::cli
