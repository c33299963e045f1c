// `urushi spheremap`: the sphere map of a BRDF under lights (paper §3.2), per pixel (the reference) or by the
// fast re-calculation of §3.3 (`--fast`), written as OpenEXR (linear radiance) or PNG (with exposure);
// `--mesh-overlay` draws the fast path's meshes over the map (the paper's Fig. 4, right), `--compare` measures
// the fast path against the reference. Errors are one line on stderr, a non-zero exit, and no output file.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/spheremap/sphere_map.h"

namespace urushi::cli {

// `argv` is what follows "urushi spheremap". Returns the process exit code.
int run_spheremap(const std::vector<std::string>& argv);

// Lights as the command line writes them, separated by ';':
//   directional X,Y,Z [colour R,G,B] [intensity I]
//   point X,Y,Z [colour R,G,B] [intensity I] [falloff KC,KL,KQ]
// in eye space (+z towards the viewer; point positions in sphere radii). Checked with validate_lights.
Result<std::vector<SphereLight>> parse_lights(const std::string& text);
// The same syntax without validate_lights' sphere-map rules (point lights may be anywhere), for lights in
// metres around an exhibit.
Result<std::vector<SphereLight>> parse_light_list(const std::string& text);

}  // namespace urushi::cli
