// `urushi brdf`: the paper's specular-frame BRDF table (§3.1) from the command line —
//   urushi brdf tabulate --brdf SPEC --budget N --out FILE    writes a table file (docs/brdf.md)
//   urushi brdf report --brdf SPEC [--budgets …] [--csv F] [--plot F.png]
//                                                             the error of the three tables against the
//                                                             source
// Errors are one line on stderr and a non-zero exit, and leave no output file.
#pragma once

#include <string>
#include <vector>

namespace urushi::cli {

// `argv` is what follows "urushi brdf". Returns the process exit code.
int run_brdf(const std::vector<std::string>& argv);

}  // namespace urushi::cli
