#include "core/render/shadow_pass.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/render/shadow_maps.h"

namespace urushi {

std::size_t key_light(std::span<const SphereLight> lights) {
  std::size_t best = lights.size();
  float most = -1.0f;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const Rgb& c = lights[i].colour;
    const float radiance = lights[i].intensity * (0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b);
    if (radiance > most) most = radiance, best = i;
  }
  return best;
}

void render_key_shadow(Rasterizer& rasterizer, std::span<const RenderPiece> pieces, const glm::mat4& view,
                       glm::vec3 towards_light, int size, KeyShadow& out) {
  // The pieces' boxes in eye space, corner by corner: they hold every shadow caster and receiver.
  std::vector<glm::vec3> corners;
  for (const RenderPiece& piece : pieces) {
    if (!piece.mesh) continue;
    const Bounds box = piece.bounds ? *piece.bounds : bounds(*piece.mesh);
    for (int corner = 0; corner < 8; ++corner) {
      const glm::vec3 p((corner & 1) ? box.max.x : box.min.x, (corner & 2) ? box.max.y : box.min.y,
                        (corner & 4) ? box.max.z : box.min.z);
      const glm::vec3 e(view * piece.model * glm::vec4(p, 1.0f));
      if (std::isfinite(e.x) && std::isfinite(e.y) && std::isfinite(e.z)) corners.push_back(e);
    }
  }
  if (corners.empty()) corners.push_back(glm::vec3(0.0f));
  float texel_depth = 0.0f;
  const ShadowProjection light = fit_directional_shadow(towards_light, corners, size, texel_depth);

  if (out.depth.width() != size || out.depth.height() != size) out.depth = Framebuffer(size, size);
  DrawState state;
  state.projection = light.projection;
  state.depth_test = true;
  state.colour_write = false;
  const Rasterizer::ClearValues clear{{0, 0, 0, 1}, 1.0f};
  const Rasterizer::ClearValues* clear_first = &clear;
  for (const RenderPiece& piece : pieces) {
    if (!piece.mesh) continue;
    state.model_view = light.view * view * piece.model;
    // A closed piece's nearest surface from the light is a face turned towards it: its back faces would only
    // fail the depth test, after a third of the map's setup and coverage (shadow_map_test.cpp).
    state.cull = piece.closed ? CullFace::kBack : CullFace::kNone;
    rasterizer.draw(*piece.mesh, state, out.depth, clear_first);
    clear_first = nullptr;
  }
  if (clear_first) rasterizer.clear(out.depth, clear.colour, clear.depth);
  auto texture = Texture::from_depth(out.depth, "shadow map");
  if (texture) out.texture = std::move(*texture);  // the size is one of the exhibit's allowed ones
  out.eye_planes = shadow_eye_planes(light, glm::mat4(1.0f), kShadowBiasTexels * texel_depth);
}

void add_light_pass(const Framebuffer& src, Framebuffer& dst, ThreadPool& pool) {
  constexpr int kBand = 16;
  const int height = std::min(src.height(), dst.height()), width = std::min(src.width(), dst.width());
  pool.parallel_for(static_cast<std::size_t>((height + kBand - 1) / kBand), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand, y1 = std::min(height, y0 + kBand);
    for (int y = y0; y < y1; ++y) {
      const RgbaF* from = src.colourf_row(y);
      RgbaF* to = dst.colourf_row(y);
      for (int x = 0; x < width; ++x) {
        to[x].r += from[x].r;
        to[x].g += from[x].g;
        to[x].b += from[x].b;
      }
    }
  });
}

}  // namespace urushi
