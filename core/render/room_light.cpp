#include "core/render/room_light.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace urushi {
namespace {

SphereLight as_sphere_light(const DistantLight& l, const glm::mat3& to_eye, const glm::mat3& turn) {
  SphereLight s;
  s.kind = SphereLight::Kind::kDirectional;
  s.direction = glm::normalize(to_eye * (turn * l.direction));
  const float peak = std::max({l.irradiance.r, l.irradiance.g, l.irradiance.b});
  s.intensity = peak;
  s.colour = l.irradiance / peak;
  return s;
}

}  // namespace

RoomLightCut cut_room_light(const EnvironmentMap& map, int lamps, int glossy_lights) {
  RoomLightCut cut;
  cut.glossy = median_cut(map, glossy_lights);
  const int free = kFixedFunctionLights - lamps;
  if (free > 0) {
    cut.diffuse = median_cut(map, free);
  } else {
    // The mean of max(cos θ, 0) over the sphere of normals is 1/4: the mean irradiance is a quarter of Σ L dω.
    for (const DistantLight& l : cut.glossy) cut.ambient += 0.25f * l.irradiance;
  }
  return cut;
}

RoomLight room_light_in_eye(const RoomLightCut& cut, const glm::mat3& to_eye, const glm::mat3& turn) {
  RoomLight out;
  for (const DistantLight& l : cut.glossy) out.glossy.push_back(as_sphere_light(l, to_eye, turn));
  for (const DistantLight& l : cut.diffuse) out.diffuse.push_back(as_sphere_light(l, to_eye, turn));
  out.ambient = cut.ambient;
  return out;
}

}  // namespace urushi

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float ggx_d(float cos_h, float a2) {
  const float c2 = cos_h * cos_h, k = c2 * (a2 - 1.0f) + 1.0f;
  return a2 / (kPi * k * k);
}

}  // namespace

CoatRoom::CoatRoom(const EnvironmentMap& map, const ClearCoat& coat, ThreadPool& pool) : map_(&map) {
  const float a2 = coat.roughness * coat.roughness;
  // The environment box-filtered to 256×128 first: finer than the lobe needs, and a bound on the work.
  const ImageRgbaF& p = map.picture();
  constexpr int kSourceW = 256, kSourceH = 128;
  std::vector<glm::vec3> source(static_cast<std::size_t>(kSourceW) * kSourceH, glm::vec3(0.0f));
  std::vector<glm::vec3> source_dir(source.size());
  std::vector<float> source_omega(kSourceH);
  for (int y = 0; y < kSourceH; ++y) {
    source_omega[static_cast<std::size_t>(y)] =
        2.0f * kPi / kSourceW * (std::cos(kPi * y / kSourceH) - std::cos(kPi * (y + 1) / kSourceH));
    for (int x = 0; x < kSourceW; ++x) {
      const int x0 = x * p.width() / kSourceW, x1 = std::max(x0 + 1, (x + 1) * p.width() / kSourceW);
      const int y0 = y * p.height() / kSourceH, y1 = std::max(y0 + 1, (y + 1) * p.height() / kSourceH);
      glm::vec3 sum(0.0f);
      for (int j = y0; j < y1; ++j)
        for (int i = x0; i < x1; ++i) sum += glm::vec3(p.at(i, j).r, p.at(i, j).g, p.at(i, j).b);
      const std::size_t k = static_cast<std::size_t>(y) * kSourceW + x;
      source[k] = sum / static_cast<float>((x1 - x0) * (y1 - y0)) * map.intensity();
      source_dir[k] = EnvironmentMap::direction_of((x + 0.5f) / kSourceW, (y + 0.5f) / kSourceH);
    }
  }
  // Where the lobe has fallen below 0.4 % of its peak: θh = 4α, so ω lies within 8α of r.
  const float cone = std::min(kPi, 8.0f * coat.roughness);
  blurred_.assign(static_cast<std::size_t>(kWidth) * kHeight, glm::vec3(0.0f));
  pool.parallel_for(kHeight, [&](std::size_t row, unsigned) {
    const int y = static_cast<int>(row);
    const float theta = kPi * (y + 0.5f) / kHeight;
    const int r0 = std::max(0, static_cast<int>((theta - cone) / kPi * kSourceH) - 1);
    const int r1 = std::min(kSourceH, static_cast<int>((theta + cone) / kPi * kSourceH) + 2);
    for (int x = 0; x < kWidth; ++x) {
      const glm::vec3 r = EnvironmentMap::direction_of((x + 0.5f) / kWidth, (y + 0.5f) / kHeight);
      glm::vec3 sum(0.0f);
      float weights = 0.0f;
      for (int j = r0; j < r1; ++j)
        for (int i = 0; i < kSourceW; ++i) {
          const std::size_t k = static_cast<std::size_t>(j) * kSourceW + i;
          const float c = glm::dot(source_dir[k], r);
          if (c <= 0.0f) continue;
          const float cos_h = std::sqrt(0.5f * (1.0f + c));  // h halfway between ω and r
          const float w = ggx_d(cos_h, a2) * c * source_omega[static_cast<std::size_t>(j)];
          sum += w * source[k];
          weights += w;
        }
      blurred_[static_cast<std::size_t>(y) * kWidth + x] = weights > 0.0f ? sum / weights : glm::vec3(0.0f);
    }
  });
  // A(μ) = ∫ f_coat cos θi dωi, by the lobe's own density on a 64×64 stratified grid (unbiased; α small).
  const BrdfPtr brdf = make_clear_coat_brdf(coat);
  albedo_.resize(kAlbedoSteps);
  for (int s = 0; s < kAlbedoSteps; ++s) {
    const float mu = (s + 0.5f) / kAlbedoSteps;
    const glm::vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
    double sum = 0.0;
    constexpr int kGrid = 64;
    for (int j = 0; j < kGrid; ++j)
      for (int i = 0; i < kGrid; ++i) {
        const float u1 = (i + 0.5f) / kGrid, u2 = (j + 0.5f) / kGrid;
        const float t2 = a2 * u2 / (1.0f - u2);
        const float c = 1.0f / std::sqrt(1.0f + t2), sn = std::sqrt(std::max(0.0f, 1.0f - c * c));
        const glm::vec3 h(sn * std::cos(2.0f * kPi * u1), sn * std::sin(2.0f * kPi * u1), c);
        const float wo_h = glm::dot(wo, h);
        if (wo_h <= 0.0f) continue;
        const glm::vec3 wi = 2.0f * wo_h * h - wo;
        if (wi.z <= 0.0f) continue;
        const float pdf = ggx_d(c, a2) * c / (4.0f * wo_h);
        const glm::vec3 f = brdf->eval(wi, wo);
        sum += static_cast<double>((0.2126f * f.r + 0.7152f * f.g + 0.0722f * f.b) * wi.z / pdf);
      }
    albedo_[static_cast<std::size_t>(s)] = static_cast<float>(sum / (kGrid * kGrid));
  }
}

glm::vec3 CoatRoom::blurred(const glm::vec3& room_direction) const {
  const glm::vec2 uv = EnvironmentMap::coordinates_of(map_->to_local(room_direction));
  const float fx = uv.x * kWidth - 0.5f, fy = std::clamp(uv.y * kHeight - 0.5f, 0.0f, kHeight - 1.0f);
  const int x0 = static_cast<int>(std::floor(fx)), y0 = std::min(static_cast<int>(fy), kHeight - 2);
  const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
  const auto at = [&](int x, int y) {
    return blurred_[static_cast<std::size_t>(y) * kWidth + static_cast<std::size_t>(((x % kWidth) + kWidth) % kWidth)];
  };
  return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), ax), glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), ax), ay);
}

glm::vec3 CoatRoom::radiance(const glm::vec3& n, const glm::mat3& eye_to_room) const {
  const float mu = std::clamp(n.z, 0.0f, 1.0f);
  const glm::vec3 r = 2.0f * mu * n - glm::vec3(0.0f, 0.0f, 1.0f);
  const int s = std::min(kAlbedoSteps - 1, static_cast<int>(mu * kAlbedoSteps));
  return blurred(glm::normalize(eye_to_room * r)) * albedo_[static_cast<std::size_t>(s)];
}

void CoatRoom::render(std::span<RgbaF> pixels, int size, const glm::mat3& eye_to_room, ThreadPool& pool) const {
  pool.parallel_for(static_cast<std::size_t>(size), [&](std::size_t row, unsigned) {
    const int fy = static_cast<int>(row);  // bottom-up
    for (int x = 0; x < size; ++x) {
      const glm::vec2 d = disc_position(x, size - 1 - fy, size);
      const float r2 = glm::dot(d, d);
      RgbaF& out = pixels[static_cast<std::size_t>(fy) * size + x];
      if (r2 >= 1.0f) {
        out = {0, 0, 0, 1};
        continue;
      }
      const glm::vec3 c = radiance(glm::vec3(d, std::sqrt(1.0f - r2)), eye_to_room);
      out = {c.r, c.g, c.b, 1.0f};
    }
  });
  extend_rim(pixels, size, true);
}

}  // namespace urushi
