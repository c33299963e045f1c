// `urushi trace`: makie ray traced per pixel (core/raytrace/makie_tracer.h), the ground truth of the kiosk's
// sphere-map path — an exhibit at a pose, or a mesh set up with `urushi render`'s scene options — to PNG (tone
// mapped as the kiosk shows it) or OpenEXR (linear radiance), with a progress bar.
#pragma once

#include <string>
#include <vector>

namespace urushi::cli {

// `argv` is what follows "urushi trace". Returns the process exit code.
int run_trace(const std::vector<std::string>& argv);

}  // namespace urushi::cli
