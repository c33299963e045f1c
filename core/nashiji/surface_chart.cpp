#include "core/nashiji/surface_chart.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <tuple>

#include "core/base/hash.h"

namespace urushi {
namespace {

// The q-quantile of `values` weighted by `weights` (both per triangle).
double weighted_quantile(std::vector<std::pair<double, double>> values, double q) {
  std::sort(values.begin(), values.end());
  double total = 0.0;
  for (const auto& [v, w] : values) total += w;
  double sum = 0.0;
  for (const auto& [v, w] : values) {
    sum += w;
    if (sum >= q * total) return v;
  }
  return values.empty() ? 0.0 : values.back().first;
}

}  // namespace

Result<SurfaceChart> SurfaceChart::make(const Mesh& mesh, const glm::mat4& model, const std::string& where) {
  if (mesh.uvs.size() != mesh.positions.size() || mesh.positions.empty())
    return error_at(where, "the mesh has no texture coordinates, and a nashiji coat is laid over its UV map");
  for (const glm::vec2& uv : mesh.uvs)
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
      return error_at(where, "the mesh has a texture coordinate that is not finite");
  SurfaceChart chart;
  const std::size_t n = mesh.triangles.size();
  chart.dp_du_.assign(n, glm::vec3(0.0f));
  chart.dp_dv_.assign(n, glm::vec3(0.0f));
  std::vector<std::pair<double, double>> lu, lv;  // (length, surface area) per triangle
  double uv_area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::uvec3 tri = mesh.triangles[i];
    const glm::dvec3 p0(model * glm::vec4(mesh.positions[tri.x], 1.0f)),
        p1(model * glm::vec4(mesh.positions[tri.y], 1.0f)), p2(model * glm::vec4(mesh.positions[tri.z], 1.0f));
    const glm::dvec2 w0(mesh.uvs[tri.x]), w1(mesh.uvs[tri.y]), w2(mesh.uvs[tri.z]);
    const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
    const glm::dvec2 d1 = w1 - w0, d2 = w2 - w0;
    const double det = d1.x * d2.y - d2.x * d1.y;
    const double area = 0.5 * glm::length(glm::cross(e1, e2));
    uv_area += 0.5 * std::abs(det);
    if (!(std::abs(det) > 1e-14)) continue;
    const glm::dvec3 pu = (e1 * d2.y - e2 * d1.y) / det, pv = (e2 * d1.x - e1 * d2.x) / det;
    chart.dp_du_[i] = glm::vec3(pu);
    chart.dp_dv_[i] = glm::vec3(pv);
    lu.push_back({glm::length(pu), area});
    lv.push_back({glm::length(pv), area});
  }
  if (!(uv_area > 0.0) || lu.empty())
    return error_at(where,
                    "the mesh's texture coordinates are all the same point (no UV map), and a nashiji coat is "
                    "laid over its UV map");
  chart.lengths_ = {weighted_quantile(lu, 0.99), weighted_quantile(lv, 0.99)};
  if (!(chart.lengths_.x > 0.0 && chart.lengths_.y > 0.0))
    return error_at(where, "the mesh's UV map has no extent on the surface");

  // j per triangle, rasterised into the grid over the unit UV square (texel centres inside the triangle).
  const int g = kChartGridSize;
  chart.grid_.assign(static_cast<std::size_t>(g) * g, 0.0f);
  const double lu_lv = chart.lengths_.x * chart.lengths_.y;
  for (std::size_t i = 0; i < n; ++i) {
    const double j =
        static_cast<double>(glm::length(glm::cross(glm::dvec3(chart.dp_du_[i]), glm::dvec3(chart.dp_dv_[i])))) / lu_lv;
    if (!(j >= kMinChartAreaRatio)) continue;
    const glm::uvec3 tri = mesh.triangles[i];
    const glm::dvec2 w[3] = {glm::dvec2(mesh.uvs[tri.x]) * double(g), glm::dvec2(mesh.uvs[tri.y]) * double(g),
                             glm::dvec2(mesh.uvs[tri.z]) * double(g)};
    const glm::dvec2 lo = glm::min(w[0], glm::min(w[1], w[2])), hi = glm::max(w[0], glm::max(w[1], w[2]));
    const int x0 = std::max(0, static_cast<int>(std::floor(lo.x - 0.5))),
              x1 = std::min(g - 1, static_cast<int>(std::ceil(hi.x)));
    const int y0 = std::max(0, static_cast<int>(std::floor(lo.y - 0.5))),
              y1 = std::min(g - 1, static_cast<int>(std::ceil(hi.y)));
    auto edge = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
      return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    };
    const double area2 = edge(w[0], w[1], w[2]);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const glm::dvec2 c(x + 0.5, y + 0.5);
        const double a = edge(w[1], w[2], c), b = edge(w[2], w[0], c), d = edge(w[0], w[1], c);
        const bool inside = area2 > 0 ? (a >= 0 && b >= 0 && d >= 0) : (a <= 0 && b <= 0 && d <= 0);
        if (inside) chart.grid_[static_cast<std::size_t>(y) * g + static_cast<std::size_t>(x)] = static_cast<float>(j);
      }
    chart.j_max_ = std::max(chart.j_max_, j);
  }
  if (!(chart.j_max_ > 0.0))
    return error_at(where, "the mesh's UV map is degenerate everywhere (no area on the surface)");

  // A wrap in u: a position carried by one vertex at u = 0 and another at u = 1 (the seam of a turned piece).
  std::map<std::tuple<float, float, float>, float> edge_u;
  for (std::size_t i = 0; i < mesh.positions.size() && !chart.wraps_u_; ++i) {
    const float u = mesh.uvs[i].x;
    if (u > 1e-4f && u < 1.0f - 1e-4f) continue;
    const glm::vec3 p = mesh.positions[i];
    const auto [it, fresh] = edge_u.try_emplace({p.x, p.y, p.z}, u);
    if (!fresh && std::abs(it->second - u) > 0.5f) chart.wraps_u_ = true;
  }
  return chart;
}

double SurfaceChart::area_ratio(double s, double t) const {
  const int g = kChartGridSize;
  const double u = s / lengths_.x, v = t / lengths_.y;
  if (!(u >= 0.0 && u < 1.0 && v >= 0.0 && v < 1.0)) return 0.0;
  const auto x = static_cast<std::size_t>(u * g), y = static_cast<std::size_t>(v * g);
  return grid_[y * static_cast<std::size_t>(g) + x];
}

bool kept_by_chart(const SurfaceChart& chart, std::uint64_t seed, std::size_t layer, const glm::vec3& centre) {
  const std::uint64_t key =
      (std::uint64_t{std::bit_cast<std::uint32_t>(centre.x)} << 32) | std::bit_cast<std::uint32_t>(centre.y);
  // The flake's stored centre (its float bits) is hashed rather than its indices, so that the thinning's uniform
  // does not correlate with the generator's own streams.
  const std::uint64_t h = mix64(mix64(seed ^ 0x6e6173686a69ull) ^ mix64(key + 0x9e3779b97f4a7c15ull * (layer + 1)));
  const double uniform = static_cast<double>(h >> 11) * 0x1.0p-53;
  return uniform * chart.max_area_ratio() < chart.area_ratio(centre.x, centre.y);
}

Result<PieceFlakes> flakes_of_chart(const NashijiCoat& coat, const SurfaceChart& chart, std::size_t flake_budget,
                                    ThreadPool* pool) {
  // Generated at ρ·j_max over the field, then thinned by j/j_max: ρ per area of the surface (header comment).
  NashijiCoat dense = coat;
  for (NashijiLayer& layer : dense.layers) layer.density_per_m2 *= chart.max_area_ratio();
  Result<PieceFlakes> made = flakes_of_rectangle(dense, chart.lengths(), flake_budget, pool);
  if (!made) return made.error();
  PieceFlakes out;
  out.flakes.reserve(made->flakes.size());
  float reach = 0.0f;
  for (const Flake& f : made->flakes)
    if (kept_by_chart(chart, coat.seed, f.layer, f.centre)) {
      out.flakes.push_back(f);
      reach = std::max(reach, f.half_axes.x + f.half_axes.z);
    }
  if (chart.wraps_u()) {
    // A flake within its reach of the seam is repeated a chart's length across it, so that the walk on either
    // side finds it whole (the copies' order follows the originals': still deterministic).
    const float lu = static_cast<float>(chart.lengths().x);
    const std::size_t kept = out.flakes.size();
    for (std::size_t i = 0; i < kept; ++i) {
      Flake f = out.flakes[i];
      if (f.centre.x < reach) {
        f.centre.x += lu;
        out.flakes.push_back(f);
      } else if (f.centre.x > lu - reach) {
        f.centre.x -= lu;
        out.flakes.push_back(f);
      }
    }
  }
  out.bytes = out.flakes.capacity() * sizeof(Flake);
  return out;
}

}  // namespace urushi
