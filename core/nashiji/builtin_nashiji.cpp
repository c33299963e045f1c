#include "core/nashiji/builtin_nashiji.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>

#include "core/brdf/presets.h"
#include "core/geometry/shapes.h"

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

namespace {

// A band across the top of a picture of the UV map (v near 1: the top of the natsume, about its pole), alpha 1
// within the moon (or, for the density map, grey 0 within a margin around it).
std::shared_ptr<const ImageRgbaF> top_band(double v_edge, bool complement) {
  constexpr int kWidth = 8, kHeight = 2048;
  auto image = std::make_shared<ImageRgbaF>(kWidth, kHeight);
  for (int y = 0; y < kHeight; ++y) {
    const double v = 1.0 - (y + 0.5) / kHeight;  // row 0 is the top of the picture, v = 1
    const double p = std::clamp((v - v_edge) * kHeight + 0.5, 0.0, 1.0);
    const float g = static_cast<float>(complement ? 1.0 - p : p);
    for (int x = 0; x < kWidth; ++x) image->at(x, y) = complement ? RgbaF{g, g, g, 1.0f} : RgbaF{0.0f, 0.0f, 0.0f, g};
  }
  return image;
}

NashijiScene natsume_scene() {
  NashijiScene s;
  const NatsumeShape shape;
  NashijiSurface natsume;
  natsume.name = "built-in natsume";
  natsume.mesh = std::make_shared<const Mesh>(make_natsume(shape));
  // v is arc length over the profile, which ends at the top's centre: the moon of radius r covers v > 1 − r/L.
  double length = 0.0;
  {
    const Mesh& m = *natsume.mesh;
    for (const glm::uvec3& t : m.triangles) {  // |∂P/∂v| = L on every triangle of a revolved arc-length chart
      const glm::vec3 e1 = m.positions[t.y] - m.positions[t.x], e2 = m.positions[t.z] - m.positions[t.x];
      const glm::vec2 d1 = m.uvs[t.y] - m.uvs[t.x], d2 = m.uvs[t.z] - m.uvs[t.x];
      const float det = d1.x * d2.y - d2.x * d1.y;
      if (std::abs(det) > 1e-9f) {
        length = glm::length((e2 * d1.x - e1 * d2.x) / det);
        break;
      }
    }
  }
  const double moon = 0.016;
  natsume.motif = top_band(1.0 - moon / length, false);
  auto metal = make_preset("gold-metallic-paint");
  natsume.motif_metal = metal ? *metal : nullptr;
  const auto clear = top_band(1.0 - (moon + 0.0015) / length, true);
  for (NashijiLayer& layer : natsume.coat.layers) {
    layer.density_map = DensityMapSource{clear, {1.0, 1.0}};  // the extent is the chart's
    layer.density_per_m2 *= 0.4;                              // as the lid: separate sparkles in deep amber
  }
  s.surfaces.push_back(std::move(natsume));
  // A key light above and to the right in front, so that its mirror band runs down the wall beside the
  // middle and the flakes tilted towards it sparkle across the front; the lid's cool lamp from the left.
  TraceLight key;
  key.direction = glm::normalize(glm::vec3(0.55f, 0.65f, 0.55f));
  key.irradiance = Rgb(1.0f, 0.95f, 0.85f) * 2.5f;
  s.lights = {key, builtin_nashiji_scene().lights[1]};
  s.target = {0.0f, 0.038f, 0.0f};
  s.distance = 0.26f;
  s.pitch_deg = 28.0f;
  s.fov_deg = 30.0f;
  return s;
}

constexpr std::string_view kPieceNames[] = {"lid", "natsume"};

}  // namespace

std::span<const std::string_view> builtin_nashiji_piece_names() {
  return kPieceNames;
}

Result<NashijiScene> builtin_nashiji_piece(std::string_view name) {
  if (name == "lid") return builtin_nashiji_scene();
  if (name == "natsume") return natsume_scene();
  std::string shown;
  for (char c : name.substr(0, 40)) shown.push_back(static_cast<unsigned char>(c) < 0x20 ? '?' : c);
  std::string names;
  for (std::string_view n : kPieceNames) names += (names.empty() ? "" : ", ") + std::string(n);
  return Error{"unknown nashiji piece '" + shown + "' (built-in pieces: " + names + ")"};
}

Result<std::unique_ptr<NashijiTracer>> make_nashiji_tracer(const NashijiScene& scene, const NashijiOptions& options,
                                                           ThreadPool& pool) {
  if (scene.surfaces.empty()) return NashijiTracer::make(scene.panel, scene.lights, options, pool);
  return NashijiTracer::make(std::span<const NashijiSurface>(scene.surfaces), scene.lights, options, pool);
}

glm::mat4 nashiji_view(const NashijiScene& scene, float yaw_deg, float pitch_deg, float distance) {
  const float yaw = glm::radians(yaw_deg), pitch = glm::radians(pitch_deg);
  const glm::vec3 eye = scene.target + distance * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                                            std::cos(pitch) * std::cos(yaw));
  return glm::lookAt(eye, scene.target, glm::vec3(0, 1, 0));
}

}  // namespace urushi
