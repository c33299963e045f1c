// The per-pixel reference sphere map (paper §3.2): every pixel inside the disc is shaded exactly, as ray
// tracing the sphere would; the fast path (fast_spheremap.h) is measured against it.
#pragma once

#include <span>

#include "core/base/thread_pool.h"
#include "core/spheremap/sphere_map.h"

namespace urushi {

// size×size, rows in bands on the pool; bit-identical for any thread count (each pixel is computed alone).
// The lights must be valid (validate_lights).
ImageRgbaF render_reference_sphere_map(const Brdf& brdf, std::span<const SphereLight> lights, int size,
                                       ThreadPool& pool);

}  // namespace urushi
