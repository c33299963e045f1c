#include "core/nashiji/builtin_nashiji.h"

#include <cmath>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>

#include "core/brdf/presets.h"

namespace urushi {
namespace {

constexpr int kMotifSize = 512;

// The makie moon: p = 1 inside a disc (anti-aliased over a texel), 0 outside; the density map is its complement.
std::shared_ptr<const ImageRgbaF> moon(glm::dvec2 size, glm::dvec2 centre, double radius, bool complement) {
  auto image = std::make_shared<ImageRgbaF>(kMotifSize, kMotifSize * size.y / size.x);
  for (int y = 0; y < image->height(); ++y)
    for (int x = 0; x < image->width(); ++x) {
      const glm::dvec2 at((x + 0.5) / image->width() * size.x, (1.0 - (y + 0.5) / image->height()) * size.y);
      const double texel = size.x / image->width();
      const double p = std::clamp((radius - glm::length(at - centre)) / texel + 0.5, 0.0, 1.0);
      const float v = static_cast<float>(complement ? 1.0 - p : p);
      image->at(x, y) = complement ? RgbaF{v, v, v, 1.0f} : RgbaF{0.0f, 0.0f, 0.0f, v};
    }
  return image;
}

}  // namespace

NashijiScene builtin_nashiji_scene() {
  NashijiScene s;
  NashijiPanel& panel = s.panel;
  panel.size_m = {0.10, 0.06};
  const glm::dvec2 centre(0.068, 0.036);
  const double radius = 0.014;
  panel.motif = moon(panel.size_m, centre, radius, false);
  auto metal = make_preset("gold-metallic-paint");
  panel.motif_metal = metal ? *metal : nullptr;
  const auto clear = moon(panel.size_m, centre, radius + 0.0015, true);
  // Sparser than the default coat: on a lid, nashiji reads as separate sparkles in deep amber, not as gold leaf.
  for (NashijiLayer& layer : panel.coat.layers) {
    layer.density_map = DensityMapSource{clear, panel.size_m};
    layer.density_per_m2 *= 0.4;
  }
  // The lid lies flat, centred on the room's origin: slab x → room x, slab y → room −z, slab z → room +y.
  panel.placement = glm::translate(glm::mat4(1.0f), glm::vec3(-0.05f, 0.0f, 0.03f)) *
                    glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1, 0, 0));
  TraceLight key;
  // Behind and above the lid, a little to the side of the mirror direction of the home view: the varnish's
  // highlight stays beside the middle while the flakes tilted towards the viewer sparkle all over.
  key.direction = glm::normalize(glm::vec3(0.3f, 0.85f, -0.45f));
  key.irradiance = Rgb(1.0f, 0.95f, 0.85f) * 2.5f;
  TraceLight lamp;
  lamp.kind = TraceLight::Kind::kPoint;
  lamp.position = {-0.25f, 0.45f, -0.1f};
  lamp.irradiance = Rgb(0.85f, 0.9f, 1.0f) * 0.15f;
  lamp.falloff = {0.0f, 0.0f, 1.0f};
  s.lights = {key, lamp};
  return s;
}

glm::mat4 nashiji_view(const NashijiScene& scene, float yaw_deg, float pitch_deg, float distance) {
  const float yaw = glm::radians(yaw_deg), pitch = glm::radians(pitch_deg);
  const glm::vec3 eye = scene.target + distance * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                                            std::cos(pitch) * std::cos(yaw));
  return glm::lookAt(eye, scene.target, glm::vec3(0, 1, 0));
}

}  // namespace urushi
