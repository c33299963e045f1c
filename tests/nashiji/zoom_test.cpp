// Issue 8's zoom consistency: explicit flakes let one "freely zoom in and out while the sparkling patterns change
// smoothly" (paper §5) — a 4× zoom of the built-in lid must show the same flakes in the same places as the full
// view. Two checks:
//  1. A window of the projection: the zoom is a 4× narrower frustum cut out of the full view's, rendered by a
//     tracer that holds only the flakes regenerated for the zoomed region (FlakeDistribution::flakes_in, as a
//     viewer zooming in would make them), against a crop of the full view rendered at 4× resolution from all
//     the lid's flakes. The pixel centres are the same rays up to float rounding, so the pictures must be equal
//     but for the odd pixel whose ray grazes a flake's outline.
//  2. A zoom camera aimed at the region (same eye, field of view 4× narrower, turned towards the region):
//     every sparkle of the full view inside the zoom's field must be a sparkle of the zoom at the place the
//     full view's ray maps to; the same check with the map shifted by a few pixels must fail for most of
//     them, so that sparkles being merely common cannot pass it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "core/nashiji/builtin_nashiji.h"
#include "core/nashiji/distribution.h"
#include "core/raytrace/camera.h"

namespace urushi {
namespace {

constexpr int kFullW = 640, kFullH = 480;      // the full view at 4× the zoom's pixel pitch ...
constexpr int kZoomW = 160, kZoomH = 120;      // ... and the zoom: a quarter of its width and height
constexpr float kNear = 0.044f, kFar = 1.88f;  // as `urushi nashiji` at the home distance 0.22 m

float luminance(const RgbaF& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

struct Lid {
  NashijiScene scene = builtin_nashiji_scene();
  glm::mat4 view = nashiji_view(scene, 0.0f, scene.pitch_deg, scene.distance);
  glm::mat4 projection = glm::perspective(glm::radians(scene.fov_deg), float(kFullW) / kFullH, kNear, kFar);
  float top = static_cast<float>(coat_thickness_m(scene.panel.coat));
  // A point of the nashiji ground, away from the moon, in the room.
  glm::vec3 room(glm::vec2 slab) const { return glm::vec3(scene.panel.placement * glm::vec4(slab, top, 1.0f)); }
};

constexpr glm::vec2 kRegion{0.03f, 0.03f};  // slab metres: the zoom's centre, on the nashiji ground

// Window coordinates (x right, y up) of a room point in a view.
glm::vec2 project(const glm::mat4& view, const glm::mat4& projection, int w, int h, glm::vec3 p) {
  const glm::vec4 clip = projection * view * glm::vec4(p, 1.0f);
  return {(clip.x / clip.w * 0.5f + 0.5f) * w, (clip.y / clip.w * 0.5f + 0.5f) * h};
}

TEST(NashijiZoom, AWindowOfTheProjectionWithRegeneratedFlakesIsACropOfTheFullView) {
  ThreadPool pool(2);
  const Lid lid;
  NashijiOptions options;
  options.spp = 1;
  auto full_tracer = NashijiTracer::make(lid.scene.panel, lid.scene.lights, options, pool);
  ASSERT_TRUE(full_tracer.ok()) << full_tracer.error().message;
  const ImageRgbaF full = (*full_tracer)->render(lid.view, lid.projection, kFullW, kFullH, pool);

  // The crop: kZoomW × kZoomH full-view pixels about the region's centre (window coordinates, y up).
  const glm::vec2 c = project(lid.view, lid.projection, kFullW, kFullH, lid.room(kRegion));
  const int x0 = static_cast<int>(c.x) - kZoomW / 2, y0 = static_cast<int>(c.y) - kZoomH / 2;
  ASSERT_TRUE(x0 >= 0 && y0 >= 0 && x0 + kZoomW <= kFullW && y0 + kZoomH <= kFullH);
  const float t = kNear * std::tan(glm::radians(lid.scene.fov_deg) / 2.0f), r = t * kFullW / kFullH;
  auto at_x = [&](int x) { return -r + 2.0f * r * static_cast<float>(x) / kFullW; };
  auto at_y = [&](int y) { return -t + 2.0f * t * static_cast<float>(y) / kFullH; };
  const glm::mat4 window = glm::frustum(at_x(x0), at_x(x0 + kZoomW), at_y(y0), at_y(y0 + kZoomH), kNear, kFar);

  // The zoom's own flakes: those of the patches under the crop's footprint on the surface, widened by 3 mm —
  // more than a refracted ray travels sideways in the 0.85 mm coat (≤ 0.9 × thickness) plus a flake's width.
  const RayCamera camera(lid.view, window, kZoomW, kZoomH);
  glm::vec2 lo(1e9f), hi(-1e9f);
  const glm::mat4 to_slab = glm::inverse(lid.scene.panel.placement);
  for (const glm::vec2 corner :
       {glm::vec2(0, 0), glm::vec2(kZoomW, 0), glm::vec2(0, kZoomH), glm::vec2(kZoomW, kZoomH)}) {
    const Ray ray = camera.primary(corner.x, corner.y);
    const glm::vec3 o(to_slab * glm::vec4(ray.origin, 1.0f)), d(glm::mat3(to_slab) * ray.direction);
    const glm::vec2 p = glm::vec2(o + ((lid.top - o.z) / d.z) * d);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  lo -= 3e-3f;
  hi += 3e-3f;
  auto distribution =
      FlakeDistribution::create(lid.scene.panel.coat, lid.scene.panel.size_m.x * lid.scene.panel.size_m.y);
  ASSERT_TRUE(distribution.ok()) << distribution.error().message;
  std::vector<Flake> region;
  for (std::size_t layer = 0; layer < lid.scene.panel.coat.layers.size(); ++layer)
    distribution->append_flakes_in(layer, lo.x, lo.y, hi.x, hi.y, region);
  ASSERT_GT(region.size(), 100u);
  ASSERT_LT(region.size(), (*full_tracer)->flake_count() / 2);  // a region, not the lid
  auto zoom_tracer = NashijiTracer::make_with_flakes(lid.scene.panel, region, lid.scene.lights, options);
  ASSERT_TRUE(zoom_tracer.ok()) << zoom_tracer.error().message;
  const ImageRgbaF zoom = (*zoom_tracer)->render(lid.view, window, kZoomW, kZoomH, pool);

  // Top-down rows: zoom row j is full row (kFullH − y0 − kZoomH) + j.
  const int row0 = kFullH - y0 - kZoomH;
  int differ = 0, sparkles = 0;
  float peak = 0.0f;
  for (int y = 0; y < kZoomH; ++y)
    for (int x = 0; x < kZoomW; ++x) {
      const float a = luminance(zoom.at(x, y)), b = luminance(full.at(x0 + x, row0 + y));
      ASSERT_EQ(zoom.at(x, y).a, 1.0f) << "the region must lie on the lid";
      peak = std::max(peak, b);
      sparkles += b > 0.5f;
      // 1 % of the value (and 1e-4 absolute, far below one 8-bit code of the darkest ground): float rounding
      // of the rays moves values far less, except where a ray changes which flake it meets.
      differ += std::abs(a - b) > 0.01f * std::max(a, b) + 1e-4f;
    }
  EXPECT_GT(sparkles, 20) << "the region must sparkle for the check to mean anything (peak " << peak << ")";
  // At most 0.5 % of the pixels (96 of 19,200): a pixel flips only where its ray passes within float rounding
  // (~1e-7 relative, ~0.02 µm at the lid) of a flake's outline or of a shadow's edge.
  EXPECT_LE(differ, kZoomW * kZoomH / 200) << differ << " pixels differ";
}

TEST(NashijiZoom, AZoomCameraAimedAtTheRegionShowsTheFullViewsSparklesInTheirPlaces) {
  ThreadPool pool(2);
  const Lid lid;
  NashijiOptions options;
  options.spp = 1;
  auto tracer = NashijiTracer::make(lid.scene.panel, lid.scene.lights, options, pool);
  ASSERT_TRUE(tracer.ok()) << tracer.error().message;
  // The full view at the kiosk's 640×480, and a zoom whose pixels are half as wide (320×240 over a field
  // 4× narrower): a flake that covers one of the full view's pixel centres covers the zoom's nearest ones.
  const int w = 320, h = 240;
  const ImageRgbaF full = (*tracer)->render(lid.view, lid.projection, kFullW, kFullH, pool);
  const glm::vec3 eye = glm::vec3(glm::inverse(lid.view)[3]);
  const glm::mat4 zoom_view = glm::lookAt(eye, lid.room(kRegion), glm::vec3(0, 1, 0));
  const float fov = 2.0f * std::atan(std::tan(glm::radians(lid.scene.fov_deg) / 2.0f) / 4.0f);
  const glm::mat4 zoom_projection = glm::perspective(fov, float(w) / h, kNear, kFar);
  const ImageRgbaF zoom = (*tracer)->render(zoom_view, zoom_projection, w, h, pool);

  // Sparkles of the full view: local maxima brighter than 0.5 (a flake facing the key light: the ground is
  // ~0.01) whose rays land inside the zoom's field, 3 pixels from its edges.
  const RayCamera full_camera(lid.view, lid.projection, kFullW, kFullH);
  auto bright_near = [&](glm::vec2 window, float level) {
    const int cx = static_cast<int>(std::floor(window.x)), cy = h - 1 - static_cast<int>(std::floor(window.y));
    for (int y = cy - 1; y <= cy + 1; ++y)
      for (int x = cx - 1; x <= cx + 1; ++x)
        if (luminance(zoom.at(x, y)) >= level) return true;
    return false;
  };
  int sparkles = 0, matched = 0, matched_shifted = 0;
  for (int y = 1; y + 1 < kFullH; ++y)
    for (int x = 1; x + 1 < kFullW; ++x) {
      const float l = luminance(full.at(x, y));
      if (l < 0.5f) continue;
      bool is_max = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) is_max &= luminance(full.at(x + dx, y + dy)) <= l;
      if (!is_max) continue;
      const Ray ray = full_camera.primary(x + 0.5f, kFullH - y - 0.5f);
      const glm::vec2 at = project(zoom_view, zoom_projection, w, h, ray.origin + ray.direction * lid.scene.distance);
      if (at.x < 4 || at.y < 4 || at.x > w - 4 - 6 || at.y > h - 4) continue;
      ++sparkles;
      // As bright as a quarter of the full view's sample: a flake's glint varies across it, and the zoom's
      // samples fall elsewhere on the flake.
      matched += bright_near(at, 0.25f * l);
      matched_shifted += bright_near(at + glm::vec2(6.0f, 0.0f), 0.25f * l);
    }
  ASSERT_GT(sparkles, 30) << "the zoom's field must hold sparkles of the full view";
  // 90 % of the sparkles, in their 3×3 zoom pixels; a map shifted by 6 zoom pixels (1.5 full-view pixels, ~1
  // flake) finds the zoom bright there by chance for far fewer.
  EXPECT_GE(matched, 0.9 * sparkles) << matched << " of " << sparkles;
  EXPECT_LE(matched_shifted, 0.5 * sparkles) << matched_shifted << " of " << sparkles << " with the map shifted";
}

}  // namespace
}  // namespace urushi
