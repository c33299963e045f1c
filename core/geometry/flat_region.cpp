#include "core/geometry/flat_region.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace urushi {

std::vector<FlatRegion> flat_regions(const Mesh& mesh, const glm::mat4& model) {
  std::vector<glm::vec3> p(mesh.positions.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = glm::vec3(model * glm::vec4(mesh.positions[i], 1.0f));
  Bounds box;
  if (!p.empty()) box = {p[0], p[0]};
  for (const glm::vec3& q : p) {
    box.min = glm::min(box.min, q);
    box.max = glm::max(box.max, q);
  }
  const double size = std::max(1e-9, static_cast<double>(glm::length(box.max - box.min)));
  // Planes keyed by their normal on a grid of 1/512 (about 0.1°) and their offset on a grid of size·1e-5:
  // generated and modelled flat faces agree far better than that, curved surfaces far worse.
  using Key = std::tuple<long, long, long, long>;
  std::map<Key, FlatRegion> regions;
  double total = 0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a(p[t.x]), b(p[t.y]), c(p[t.z]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double twice = glm::length(n);
    if (!(twice > 0)) continue;
    const double area = 0.5 * twice;
    total += area;
    const glm::dvec3 u = n / twice;
    const double offset = glm::dot(u, a);
    const Key key{std::lround(u.x * 512), std::lround(u.y * 512), std::lround(u.z * 512),
                  std::lround(offset / (size * 1e-5))};
    auto [it, fresh] = regions.try_emplace(key);
    FlatRegion& r = it->second;
    if (fresh) {
      r.normal = glm::vec3(u);
      r.offset = static_cast<float>(offset);
      r.bounds = {glm::vec3(a), glm::vec3(a)};
    }
    r.area += area;
    for (const glm::dvec3& v : {a, b, c}) {
      r.bounds.min = glm::min(r.bounds.min, glm::vec3(v));
      r.bounds.max = glm::max(r.bounds.max, glm::vec3(v));
    }
  }
  std::vector<FlatRegion> out;
  for (auto& [key, r] : regions) {
    r.share = total > 0 ? r.area / total : 0;
    out.push_back(r);
  }
  std::stable_sort(out.begin(), out.end(), [](const FlatRegion& x, const FlatRegion& y) { return x.area > y.area; });
  return out;
}

std::optional<FlatRegion> mirror_face(const std::vector<FlatRegion>& regions, glm::vec3 up, double min_share) {
  const glm::vec3 u = glm::normalize(up);
  for (const FlatRegion& r : regions)  // largest first
    if (r.share >= min_share && glm::dot(r.normal, u) >= 0.5f) return r;
  return std::nullopt;
}

}  // namespace urushi
