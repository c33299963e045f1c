#include "core/render/coat_transmittance.h"

#include <algorithm>
#include <numbers>

#include "core/brdf/clear_coat.h"

namespace urushi {

float hemispherical_coat_transmittance(float ior) {
  const float f0 = clear_coat_f0(ior);
  return 1.0f - f0 - (1.0f - f0) / 21.0f;
}

void coated_urushi_colours(const Mesh& mesh, const glm::mat4& model_view, std::span<const SphereLight> lights,
                           const glm::vec3& ambient, const glm::vec3& tint, float ior, ThreadPool& pool,
                           std::vector<glm::vec4>& out) {
  struct Towards {
    glm::vec3 direction, radiance;  // radiance: E · tint / π
  };
  std::vector<Towards> sources;
  for (const SphereLight& l : lights) {
    const glm::vec3 d = l.kind == SphereLight::Kind::kDirectional ? l.direction : l.position;
    sources.push_back({glm::normalize(d), l.colour * l.intensity * tint * std::numbers::inv_pi_v<float>});
  }
  const glm::vec3 ambient_radiance =
      ambient * tint * (hemispherical_coat_transmittance(ior) * std::numbers::inv_pi_v<float>);
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(model_view)));
  const std::size_t n = mesh.positions.size();
  out.resize(n);
  constexpr std::size_t kBlock = 4096;
  pool.parallel_for((n + kBlock - 1) / kBlock, [&](std::size_t block, unsigned) {
    const std::size_t end = std::min(n, (block + 1) * kBlock);
    for (std::size_t i = block * kBlock; i < end; ++i) {
      const glm::vec3 eye = glm::vec3(model_view * glm::vec4(mesh.positions[i], 1.0f));
      glm::vec3 normal = normal_matrix * mesh.normals[i];
      const float length = glm::length(normal);
      if (length > 0.0f) normal /= length;
      const float eye_length = glm::length(eye);
      const float n_v = eye_length > 0.0f ? std::max(0.0f, -glm::dot(normal, eye) / eye_length) : 1.0f;
      const float t_o = coat_transmittance(ior, n_v);
      glm::vec3 c = ambient_radiance;
      for (const Towards& s : sources) {
        const float n_l = glm::dot(normal, s.direction);
        if (n_l > 0.0f) c += s.radiance * (coat_transmittance(ior, n_l) * n_l);
      }
      out[i] = glm::vec4(c * t_o, 1.0f);
    }
  });
}

}  // namespace urushi
