// `urushi fidelity`: an exhibit rendered both ways at one pose and lighting — by the kiosk (sphere maps,
// core/render) and by the ray tracer (core/raytrace/makie_tracer.h) — and the difference as numbers
// (CIEDE2000 on the metal and on the lacquer, fidelity.json and one line on stdout) and as a heat map beside
// the two pictures (fidelity.png).
#pragma once

#include <string>
#include <vector>

namespace urushi::cli {

// `argv` is what follows "urushi fidelity". Returns the process exit code.
int run_fidelity(const std::vector<std::string>& argv);

}  // namespace urushi::cli
