#include "core/spheremap/fast_spheremap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/image/text.h"
#include "core/raster/rasterizer.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
// The angular scale (radians) over which rings crowd towards the terminator.
constexpr float kRimWidth = 0.15f;

// The polar frame of the reflection directions around a light: R(θ, φ) = cos θ l + sin θ (cos φ e1 + sin φ e2),
// with φ = 0 towards R = −V.
struct RingFrame {
  glm::vec3 l, e1, e2;
  float theta_t;  // the terminator
};

RingFrame ring_frame(const glm::vec3& l) {
  const glm::vec3 v(0, 0, 1);
  RingFrame f;
  f.l = l;
  f.theta_t = std::acos(std::clamp(-l.z, -1.0f, 1.0f));
  glm::vec3 towards = -v + l.z * l;  // −V without its component along l
  if (glm::length(towards) < 1e-6f) towards = glm::cross(l, std::abs(l.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
  f.e1 = glm::normalize(towards);
  f.e2 = glm::cross(l, f.e1);
  return f;
}

// A ring θ of the frame, with its sine and cosine worked out once.
struct Ring {
  const RingFrame& f;
  float cos_theta, sin_theta;
  Ring(const RingFrame& frame, float theta) : f(frame), cos_theta(std::cos(theta)), sin_theta(std::sin(theta)) {}
};

// The sphere normal whose reflection of the view ray is R(θ, φ) on the ring, or false at R = −V itself (the
// whole rim).
bool normal_at(const Ring& ring, float cos_phi, float sin_phi, glm::vec3& n) {
  const glm::vec3 r = ring.cos_theta * ring.f.l + ring.sin_theta * (cos_phi * ring.f.e1 + sin_phi * ring.f.e2);
  const glm::vec3 h = r + glm::vec3(0, 0, 1);
  const float len = glm::length(h);
  if (len < 1e-7f) return false;
  n = h / len;
  n.z = std::max(n.z, 0.0f);
  return true;
}

// A point of a ring's image in the disc, at azimuth φ, with the arc length from φ = 0.
struct RingSample {
  float cos_phi, sin_phi;
  glm::vec2 p;
  float length;
};

// The image of the ring θ as a polyline whose chords are at most max_chord long: uniform in φ, then bisected
// where the image moves fast — rings near the terminator sweep along half the rim while φ crosses a tiny range
// around 0, and a chord there would cut straight across the disc. Azimuths travel as (cos φ, sin φ): a span's
// midpoint is the normalised sum of its ends, no trigonometry.
void trace_ring(const Ring& ring, float max_chord, std::vector<RingSample>& out) {
  constexpr int kStart = 32, kMaxDepth = 24;
  static const std::array<glm::vec2, kStart + 1> start = [] {
    std::array<glm::vec2, kStart + 1> a{};
    for (int i = 0; i <= kStart; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / kStart;
      a[static_cast<std::size_t>(i)] = glm::vec2(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)));
    }
    return a;
  }();
  auto point = [&](glm::vec2 cs) {
    glm::vec3 n;
    if (!normal_at(ring, cs.x, cs.y, n)) n = glm::vec3(0, 0, 1);
    return glm::vec2(n.x, n.y);
  };
  struct Span {
    glm::vec2 cs0, cs1, p0, p1;
    int depth;
  };
  std::array<Span, kStart + kMaxDepth + 1> stack;  // depth first: at most one pending sibling per level
  std::size_t top = 0;
  std::array<glm::vec2, kStart + 1> points;
  for (std::size_t i = 0; i <= kStart; ++i) points[i] = point(start[i]);
  out.clear();
  out.push_back({1.0f, 0.0f, points[0], 0.0f});
  for (int i = kStart - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    stack[top++] = {start[k], start[k + 1], points[k], points[k + 1], 0};
  }
  while (top > 0) {  // leftmost span on top: samples come out in order of φ
    const Span sp = stack[--top];
    if (sp.depth < kMaxDepth && glm::length(sp.p1 - sp.p0) > max_chord) {
      const glm::vec2 mid = glm::normalize(sp.cs0 + sp.cs1);
      const glm::vec2 pm = point(mid);
      stack[top++] = {mid, sp.cs1, pm, sp.p1, sp.depth + 1};
      stack[top++] = {sp.cs0, mid, sp.p0, pm, sp.depth + 1};
      continue;
    }
    out.push_back({sp.cs1.x, sp.cs1.y, sp.p1, out.back().length + glm::length(sp.p1 - sp.p0)});
  }
}

// θ of rings 0 … count, 0 to theta_last: uniform in g(θ) = log(1 + θ/w) − log(1 + (θt − θ)/w_rim), dense near the
// highlight (where the lobe changes over w) and near the terminator, whose rings run along the rim of the lit
// side: there the view grazes the sphere and the radiance changes within a few pixels of the rim.
std::vector<float> ring_angles(float theta_last, float width, int count) {
  auto g = [&](float theta) {
    return std::log1p(theta / width) - std::log1p((theta_last - theta) / kRimWidth);
  };
  const float g0 = g(0.0f), g1 = g(theta_last);
  std::vector<float> thetas(static_cast<std::size_t>(count) + 1);
  thetas.front() = 0.0f;
  thetas.back() = theta_last;
  // g is increasing and smooth: Newton from the previous ring converges in a few steps (g' = 1/(w + θ) +
  // 1/(w_rim + θt − θ)), kept inside the bracket [previous ring, θt].
  float theta = 0.0f;
  for (int k = 1; k < count; ++k) {
    const float target = g0 + (g1 - g0) * static_cast<float>(k) / static_cast<float>(count);
    float lo = theta, hi = theta_last;
    for (int i = 0; i < 8; ++i) {
      const float value = g(theta) - target;
      if (value < 0.0f) lo = theta; else hi = theta;
      const float slope = 1.0f / (width + theta) + 1.0f / (kRimWidth + theta_last - theta);
      float next = theta - value / slope;
      if (!(next > lo && next < hi)) next = 0.5f * (lo + hi);
      if (std::abs(next - theta) < 1e-6f * theta_last) {
        theta = next;
        break;
      }
      theta = next;
    }
    thetas[static_cast<std::size_t>(k)] = theta;
  }
  return thetas;
}

}  // namespace

float lobe_width(const Brdf& brdf) {
  const float psi = 30.0f * kPi / 180.0f;
  const glm::vec3 wi(std::sin(psi), 0.0f, std::cos(psi));
  const glm::vec3 s = mirror(wi);
  const glm::vec3 axis(0, 1, 0);  // turn ωo away from s out of the plane of incidence, staying above the horizon
  auto value = [&](float theta) {
    const glm::vec3 wo = std::cos(theta) * s + std::sin(theta) * axis;
    return luminance(brdf.eval(wi, wo));
  };
  const float peak = value(0.0f), floor = value(1.0f);
  const float half = floor + 0.5f * (peak - floor);
  if (!(peak > floor)) return 0.6f;
  float lo = 0.0f, hi = 1.0f;
  for (int i = 0; i < 30; ++i) {
    const float mid = 0.5f * (lo + hi);
    (value(mid) > half ? lo : hi) = mid;
  }
  return std::clamp(0.5f * (lo + hi), 0.005f, 0.6f);
}

LightMesh build_light_mesh(const Brdf& brdf, const SphereLight& light, float width, int map_size,
                           const SphereMapMeshOptions& options) {
  LightMesh mesh;
  const glm::vec3 l = glm::normalize(light.kind == SphereLight::Kind::kDirectional ? light.direction : light.position);
  const RingFrame frame = ring_frame(l);
  // Stop a hair inside the terminator, where the radiance is zero anyway: on it R = −V has no one normal.
  const float theta_last = frame.theta_t * (1.0f - 1e-4f);
  if (theta_last <= 1e-4f) return mesh;
  const int rings = std::max(1, options.rings);
  const std::span<const SphereLight> one(&light, 1);
  const std::size_t expected = static_cast<std::size_t>(rings) * static_cast<std::size_t>(options.min_segments + 16);
  mesh.positions.reserve(expected);
  mesh.radiance.reserve(expected);
  mesh.triangles.reserve(2 * expected);

  // No pixel centre of a size×size map lies closer to the rim than half a pixel, and within that last half
  // pixel the view grazes the sphere and a lobe tilted towards grazing (|Cxy| > Cz) soars: vertices on the rim
  // are shaded at the outermost pixel centre's normal, not at the rim itself, or their value would leak
  // inwards across the whole last ring of triangles.
  const float rim_radius = 1.0f - 1.0f / static_cast<float>(std::max(2, map_size));
  const float rim_nz = std::sqrt(1.0f - rim_radius * rim_radius);
  const float push = 1.0f / std::cos(std::min(options.edge, 0.7f));  // twice the sagitta of the widest rim chord
  auto add_vertex = [&](const glm::vec3& n) {
    glm::vec3 shade = n;
    if (n.z < rim_nz) {
      const float r = glm::length(glm::vec2(n));
      shade = r > 0.0f ? glm::vec3(glm::vec2(n) * (rim_radius / r), rim_nz) : glm::vec3(0, 0, 1);
    }
    mesh.radiance.push_back(sphere_radiance(brdf, one, shade));
    // Vertices within the outermost pixel's reach of the rim move out onto a circle just outside it, so that
    // the chords between them (at most options.edge apart) never cut pixels off the disc.
    glm::vec2 p(n.x, n.y);
    const float r = glm::length(p);
    if (r > rim_radius) p *= push / r;
    mesh.positions.push_back(p);
  };

  glm::vec3 n;
  normal_at(Ring(frame, 0.0f), 1.0f, 0.0f, n);
  add_vertex(n);  // the highlight centre

  // Each ring gets as many vertices as its length in the disc asks for (options.edge, at least options.min_segments),
  // so that triangles stay roughly as wide as they are long: tiny rings round the highlight need few.
  std::vector<RingSample> curve;
  std::vector<unsigned> previous{0u}, current;
  const std::vector<float> thetas = ring_angles(theta_last, width, rings);
  for (int k = 1; k <= rings; ++k) {
    const float theta = thetas[static_cast<std::size_t>(k)];
    const Ring ring(frame, theta);
    trace_ring(ring, options.edge, curve);
    const float total = curve.back().length;
    const int segments = std::clamp(static_cast<int>(std::ceil(total / options.edge)), options.min_segments,
                                    std::max(options.min_segments, options.max_segments));
    current.clear();
    std::size_t i = 0;
    for (int j = 0; j < segments; ++j) {
      const float target = total * static_cast<float>(j) / static_cast<float>(segments);
      while (i + 2 < curve.size() && curve[i + 1].length < target) ++i;
      const float l0 = curve[i].length, l1 = curve[i + 1].length;
      const float a = l1 > l0 ? (target - l0) / (l1 - l0) : 0.0f;
      // Between two samples, (cos φ, sin φ) interpolated and renormalised: the sample points are close enough
      // (a chord of at most edge/2) that this is the azimuth at that share of the arc to well within a pixel.
      const glm::vec2 cs = glm::normalize(glm::mix(glm::vec2(curve[i].cos_phi, curve[i].sin_phi),
                                                   glm::vec2(curve[i + 1].cos_phi, curve[i + 1].sin_phi), a));
      if (!normal_at(ring, cs.x, cs.y, n)) n = glm::vec3(0, 0, 1);
      current.push_back(static_cast<unsigned>(mesh.positions.size()));
      add_vertex(n);
    }
    // Stitch to the ring inside: both start on the radial curve φ = 0 and run the same way, so advancing on
    // whichever ring's next vertex comes first in relative arc length zips the two together. (Merging by φ, or
    // by the shorter diagonal, was tried and folds far more triangles over: near the rim the map onto the disc
    // shears φ, and the rings' rim arcs mislead the diagonals.)
    const std::size_t na = previous.size(), nb = current.size();
    std::size_t ia = 0, ib = 0;
    while (ia < na || ib < nb) {
      const bool advance_a = ib == nb || (ia < na && (ia + 1) * nb < (ib + 1) * na);
      if (advance_a) {
        if (na > 1) mesh.triangles.push_back({previous[ia % na], previous[(ia + 1) % na], current[ib % nb]});
        ++ia;
      } else {
        mesh.triangles.push_back({previous[ia % na], current[(ib + 1) % nb], current[ib % nb]});
        ++ib;
      }
    }
    std::swap(previous, current);
  }
  return mesh;
}

struct FastSphereMap::Impl {
  Impl(ThreadPool& p, SphereMapMeshOptions o) : pool(p), rasterizer(p), options(o) {}
  ThreadPool& pool;
  Rasterizer rasterizer;
  SphereMapMeshOptions options;
  const Brdf* measured = nullptr;  // the BRDF whose lobe width is cached
  float width = 0.1f;
  std::vector<LightMesh> meshes;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec4> colours;
  std::vector<glm::uvec3> triangles;
};

FastSphereMap::FastSphereMap(ThreadPool& pool, SphereMapMeshOptions options)
    : impl_(std::make_unique<Impl>(pool, options)) {}
FastSphereMap::~FastSphereMap() = default;

const std::vector<LightMesh>& FastSphereMap::meshes() const { return impl_->meshes; }

void FastSphereMap::render(const Brdf& brdf, std::span<const SphereLight> lights, Framebuffer& target) {
  Impl& m = *impl_;
  if (m.measured != &brdf) {
    m.width = lobe_width(brdf);
    m.measured = &brdf;
  }
  m.meshes.resize(lights.size());
  m.pool.parallel_for(lights.size(), [&](std::size_t i, unsigned) {
    m.meshes[i] = build_light_mesh(brdf, lights[i], m.width, target.width(), m.options);
  });

  m.positions.clear();
  m.colours.clear();
  m.triangles.clear();
  for (const LightMesh& mesh : m.meshes) {
    const auto base = static_cast<unsigned>(m.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      m.positions.emplace_back(mesh.positions[v], 0.0f);
      m.colours.emplace_back(mesh.radiance[v], 0.0f);  // alpha adds nothing: the clear's 1 stays
    }
    for (const glm::uvec3& t : mesh.triangles) m.triangles.push_back(t + glm::uvec3(base));
  }

  const Rasterizer::ClearValues black{RgbaF{0, 0, 0, 1}, 1.0f};
  DrawState state;  // identity matrices: disc coordinates are normalised device coordinates
  state.clamp_vertex_colour = false;
  state.blend = Blend::kAdditive;
  VertexArrays arrays;
  arrays.positions = m.positions;
  arrays.colours = m.colours;
  arrays.triangles = m.triangles;
  m.rasterizer.draw(arrays, state, target, &black);
}

ImageRgbaF FastSphereMap::image(const Framebuffer& target) {
  ImageRgbaF map = target.to_image_f();
  extend_rim(map);
  return map;
}

ImageRgba8 draw_mesh_overlay(const ImageRgba8& picture, std::span<const LightMesh> meshes) {
  static constexpr Rgba8 kColours[] = {{80, 220, 255, 200}, {255, 120, 200, 200}, {160, 255, 120, 200},
                                       {255, 220, 90, 200}, {190, 150, 255, 200}};
  ImageRgba8 out = picture;
  const double half = 0.5 * picture.width();
  auto to_pixel = [&](const glm::vec2& p) {
    return glm::dvec2((p.x + 1.0) * half - 0.5, (1.0 - p.y) * half - 0.5);
  };
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const Rgba8 colour = kColours[i % std::size(kColours)];
    for (const glm::uvec3& t : meshes[i].triangles) {
      for (int e = 0; e < 3; ++e) {
        const glm::dvec2 a = to_pixel(meshes[i].positions[t[e]]), b = to_pixel(meshes[i].positions[t[(e + 1) % 3]]);
        draw_line(out, a.x, a.y, b.x, b.y, colour, 1.0);
      }
    }
  }
  return out;
}

}  // namespace urushi
