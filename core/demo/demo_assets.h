// Built-in pictures for the demo scene, the conformance scenes and the benchmarks, made procedurally so that
// they need no files: a makie texture (RGB = the coloured urushi, alpha = the fraction p of the surface the
// gold powder covers, paper §4.2) and a sphere map of a gold finish under one light (paper §3.2, Fig. 4).
// They stand in until the BRDF, sphere-map and makie modules make the real ones from measurements and photos.
#pragma once

#include <glm/glm.hpp>

#include "core/image/image.h"

namespace urushi {

// A size×size makie pattern: black (roiro) ground, a band of red (shu) urushi, waves (seigaiha) and a scatter of
// sprinkled gold whose density fades at the edges (bokashi). RGB is sRGB-encoded, alpha linear.
ImageRgba8 make_demo_makie_texture(int size);

// A size×size sphere map (FIXED_FUNCTION.md's layout; rows top-down, as files store them) of a gold metallic
// finish lit from `light` (eye space, towards the light), sRGB-encoded. Texels outside the unit disc repeat the
// rim so that filtering at the rim does not darken it.
ImageRgba8 make_demo_sphere_map(int size, glm::vec3 light);

}  // namespace urushi
