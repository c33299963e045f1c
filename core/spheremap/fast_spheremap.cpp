#include "core/spheremap/fast_spheremap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/base/fast_math.h"
#include "core/image/text.h"
#include "core/raster/rasterizer.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
// The angular scale (radians) over which rings crowd towards the terminator.
constexpr float kRimWidth = 0.15f;
// Where, as a share of a lobe mesh's reach, the disc mesh starts taking the light over (FastSphereMap's shared path).
constexpr float kBlendStart = 0.5f;
// The lobe meshes' least ring density, relative to that at the peak, squared (lobe_ring_angles).
constexpr float kLobeRingFloor = 0.05f;
// How far down a lobe must have fallen where its lobe mesh ends for the shared path to be chosen (kAuto).
constexpr float kTail = 0.01f;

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
  if (glm::length(towards) < 1e-6f)
    towards = glm::cross(l, std::abs(l.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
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
  auto g = [&](float theta) { return std::log1p(theta / width) - std::log1p((theta_last - theta) / kRimWidth); };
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
      if (value < 0.0f)
        lo = theta;
      else
        hi = theta;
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

// θ of rings 0 … count of a lobe mesh that stops at `cap`, short of the terminator: spaced so that Gouraud
// interpolation between rings errs alike everywhere, for a lobe 2^−(θ/w)² (half its peak at w): linear
// interpolation over Δθ errs by |f″|Δθ²/8, so the rings' density goes as √|f″|, with a floor for the inflection
// (where f″ = 0 but f′ does not) and for the tail, where the disc mesh takes the light over (kBlendStart).
std::vector<float> lobe_ring_angles(float cap, float width, int count) {
  constexpr int kSteps = 256;
  const float a = std::log(2.0f);
  std::array<float, kSteps + 1> cumulative{};
  auto density = [&](float theta) {
    const float x = theta / width;
    return std::sqrt(std::abs(4.0f * a * a * x * x - 2.0f * a) * std::exp(-a * x * x) / (2.0f * a) + kLobeRingFloor);
  };
  float previous = density(0.0f);
  for (int i = 1; i <= kSteps; ++i) {
    const float d = density(cap * static_cast<float>(i) / kSteps);
    cumulative[static_cast<std::size_t>(i)] = cumulative[static_cast<std::size_t>(i - 1)] + 0.5f * (previous + d);
    previous = d;
  }
  std::vector<float> thetas(static_cast<std::size_t>(count) + 1);
  std::size_t i = 0;
  for (int k = 0; k <= count; ++k) {
    const float target = cumulative.back() * static_cast<float>(k) / static_cast<float>(count);
    while (i + 1 < kSteps && cumulative[i + 1] < target) ++i;
    const float span = cumulative[i + 1] - cumulative[i];
    const float t = span > 0.0f ? std::clamp((target - cumulative[i]) / span, 0.0f, 1.0f) : 0.0f;
    thetas[static_cast<std::size_t>(k)] = cap * (static_cast<float>(i) + t) / kSteps;
  }
  thetas.back() = cap;
  return thetas;
}

// Whether the lobe has fallen to kTail of its height above its floor at lobe_extent widths (at 30° incidence, as
// lobe_width measures): the disc mesh can take a light over only where the lobe's tail is flat. A Lafortune lobe
// falls like a Gaussian (0.2 % at 3 widths); GGX's tail falls like θ⁻⁴ and at 3 widths of the urushi coat
// (roughness 0.06) is still at 4.6 %, which a coarse disc mesh cannot carry (measured there: 5.6 % of peak in the
// highlights shared, 3.6 % with one mesh per light).
bool lobe_ends_within(const Brdf& brdf, float theta) {
  const float psi = 30.0f * kPi / 180.0f;
  const glm::vec3 wi(std::sin(psi), 0.0f, std::cos(psi));
  const glm::vec3 s = mirror(wi);
  auto value = [&](float t) { return luminance(brdf.eval(wi, std::cos(t) * s + std::sin(t) * glm::vec3(0, 1, 0))); };
  const float peak = value(0.0f);
  float floor = peak;
  // The floor (the diffuse part) is taken short of the horizon, where f itself may drop to 0.
  for (int i = 1; i <= 48; ++i) floor = std::min(floor, value(1.2f * static_cast<float>(i) / 48.0f));
  return !(peak > floor) || value(theta) - floor <= kTail * (peak - floor);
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

namespace {

// Where a vertex near the rim is shaded and drawn. No pixel centre of a size×size map lies closer to the rim
// than half a pixel, and within that last half pixel the view grazes the sphere and a lobe tilted towards
// grazing (|Cxy| > Cz) soars: vertices on the rim are shaded at the outermost pixel centre's normal, not at the
// rim itself, or their value would leak inwards across the whole last ring of triangles. Vertices within the
// outermost pixel's reach of the rim are drawn on a circle just outside it (`push`: twice the sagitta of the
// widest rim chord), so that the chords between them never cut pixels off the disc.
struct RimRule {
  float rim_radius, rim_nz, push;
  RimRule(int map_size, float widest_chord_angle)
      : rim_radius(1.0f - 1.0f / static_cast<float>(std::max(2, map_size))),
        rim_nz(std::sqrt(1.0f - rim_radius * rim_radius)),
        push(1.0f / std::cos(std::min(widest_chord_angle, 0.7f))) {}
  glm::vec3 shade(const glm::vec3& n) const {
    if (n.z >= rim_nz) return n;
    const float r = glm::length(glm::vec2(n));
    return r > 0.0f ? glm::vec3(glm::vec2(n) * (rim_radius / r), rim_nz) : glm::vec3(0, 0, 1);
  }
  glm::vec2 place(const glm::vec3& n) const {
    glm::vec2 p(n.x, n.y);
    const float r = glm::length(p);
    return r > rim_radius ? p * (push / r) : p;
  }
};

// Which rings one light's mesh has: θ from 0 to theta_last in `rings` steps, either the whole mesh of §3.3 out
// to the terminator (ring_angles) or a lobe mesh that stops short of it (lobe_ring_angles, and as many segments
// per ring as chord_segments asks for).
struct RingPlan {
  float theta_last;
  int rings;
  bool lobe;
  int min_segments;
  float chord_error;  // of a lobe mesh's rings, as a share of the peak
};

// Segments a ring θ needs so that its chords, cutting inside the ring by their sagitta, err by at most `error`
// of the lobe's peak, for a lobe 2^−(θ/w)², half its peak at w: the chord of angle 2π/M strays inwards by
// θ·π²/(2M²) in θ, where the lobe falls at |f′| = 2 ln 2 θ/w² f. Largest at θ = w/√ln 2 (27 segments at 0.5 %),
// few near the peak, where the lobe is flat, and few in the tail, where it is small.
int chord_segments(float theta, float width, float error) {
  const float x2 = (theta / width) * (theta / width);
  const float need = std::log(2.0f) * x2 * std::exp2(-x2) / error;
  return static_cast<int>(std::ceil(kPi * std::sqrt(need)));
}

// The rings of `plan` around the light, shaded with the light alone; `outer` receives the index of the first
// vertex of the last ring (the vertices from there on are that ring's). A lobe mesh's last ring carries zero
// (FastSphereMap's shared path) and is not shaded. Given `shade_later`, no vertex is shaded: each one's shading
// normal is left there and its radiance zero, for FastSphereMap to shade them across the pool (whole meshes only).
LightMesh ring_mesh(const Brdf& brdf, const SphereLight& light, const RingFrame& frame, const RingPlan& plan,
                    float width, int map_size, const SphereMapMeshOptions& options, std::size_t* outer,
                    std::vector<glm::vec3>* shade_later = nullptr) {
  LightMesh mesh;
  const std::size_t expected = static_cast<std::size_t>(plan.rings) * static_cast<std::size_t>(plan.min_segments + 16);
  mesh.positions.reserve(expected);
  mesh.radiance.reserve(expected);
  mesh.triangles.reserve(2 * expected);
  const RimRule rim(map_size, options.edge);
  if (shade_later) shade_later->clear();
  auto add_vertex = [&](const glm::vec3& n, bool shade) {
    if (shade_later) {
      shade_later->push_back(rim.shade(n));
      mesh.radiance.emplace_back(0.0f);
    } else {
      mesh.radiance.push_back(shade ? sphere_radiance(brdf, light, SpherePoint(rim.shade(n))) : Rgb(0.0f));
    }
    mesh.positions.push_back(rim.place(n));
  };

  glm::vec3 n;
  normal_at(Ring(frame, 0.0f), 1.0f, 0.0f, n);
  add_vertex(n, true);  // the highlight centre
  if (outer) *outer = 0;

  // Each ring gets as many vertices as its length in the disc asks for (options.edge, at least options.min_segments),
  // so that triangles stay roughly as wide as they are long: tiny rings round the highlight need few.
  std::vector<RingSample> curve;
  std::vector<unsigned> previous{0u}, current;
  const std::vector<float> thetas = plan.lobe ? lobe_ring_angles(plan.theta_last, width, plan.rings)
                                              : ring_angles(plan.theta_last, width, plan.rings);
  for (int k = 1; k <= plan.rings; ++k) {
    const float theta = thetas[static_cast<std::size_t>(k)];
    const Ring ring(frame, theta);
    const bool shade = !(plan.lobe && k == plan.rings);
    trace_ring(ring, options.edge, curve);
    const float total = curve.back().length;
    int wanted = static_cast<int>(std::ceil(total / options.edge));
    if (plan.lobe) wanted = std::max(wanted, chord_segments(theta, width, plan.chord_error));
    const int segments = std::clamp(wanted, plan.min_segments, std::max(plan.min_segments, options.max_segments));
    current.clear();
    if (outer) *outer = mesh.positions.size();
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
      add_vertex(n, shade);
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

glm::vec3 light_direction(const SphereLight& light) {
  return glm::normalize(light.kind == SphereLight::Kind::kDirectional ? light.direction : light.position);
}

// Stop a hair inside the terminator, where the radiance is zero anyway: on it R = −V has no one normal.
float last_ring_angle(const RingFrame& frame) {
  return frame.theta_t * (1.0f - 1e-4f);
}

// The shared disc mesh: a polar grid in disc coordinates, `rings` circles at normals uniformly spaced in the
// polar angle α of N (r = sin α, which crowds them in r towards the rim, where the view grazes the sphere and
// the radiance changes within a few pixels), each with the same `sectors` vertices, quads split in two; the
// outermost circle is the rim, shaded and drawn by RimRule. Being a regular grid, a point of the disc is located
// in it in O(log rings), which is what the lobe meshes need to know what the disc mesh draws under them.
struct DiscMesh {
  int size = 0, rings = 0, sectors = 0;  // what it was built for
  std::vector<float> radii;              // of each circle as drawn, the centre's 0 first
  std::vector<glm::vec2> positions;
  std::vector<SpherePoint> points;     // where each vertex is shaded, with its shading frame
  std::vector<glm::vec3> reflections;  // the view ray reflected there: θ of a light is its angle to the light
  std::vector<glm::uvec3> triangles;

  unsigned vertex(int ring, int sector) const {
    return ring == 0 ? 0u : static_cast<unsigned>(1 + (ring - 1) * sectors + (sector % sectors));
  }

  void build(int map_size, int ring_count, int sector_count) {
    size = map_size;
    rings = std::max(2, ring_count);
    sectors = std::max(8, sector_count);
    const RimRule rim(map_size, kPi / static_cast<float>(sectors));
    positions.assign(1, glm::vec2(0.0f));
    points.assign(1, SpherePoint(glm::vec3(0, 0, 1)));
    reflections.assign(1, glm::vec3(0, 0, 1));
    radii.assign(1, 0.0f);
    triangles.clear();
    // Circles 1 … rings − 1 uniformly in α up to the outermost pixel centre; circle `rings` on the rim.
    const float alpha_rim = std::asin(rim.rim_radius);
    for (int i = 1; i <= rings; ++i) {
      const float alpha = i == rings ? 0.5f * kPi : alpha_rim * static_cast<float>(i) / static_cast<float>(rings - 1);
      const float s = std::sin(alpha), c = std::cos(alpha);
      for (int j = 0; j < sectors; ++j) {
        const double phi = 2.0 * std::numbers::pi * j / sectors;
        const glm::vec3 n(s * static_cast<float>(std::cos(phi)), s * static_cast<float>(std::sin(phi)), c);
        points.emplace_back(rim.shade(n));
        const glm::vec3& shaded = points.back().n;
        reflections.push_back(2.0f * shaded.z * shaded - glm::vec3(0, 0, 1));
        positions.push_back(i == rings ? glm::vec2(n) * rim.push : glm::vec2(n));
      }
      radii.push_back(glm::length(positions.back()));
    }
    for (int j = 0; j < sectors; ++j) triangles.push_back({0u, vertex(1, j), vertex(1, j + 1)});
    for (int i = 1; i < rings; ++i)
      for (int j = 0; j < sectors; ++j) {
        triangles.push_back({vertex(i, j), vertex(i, j + 1), vertex(i + 1, j + 1)});
        triangles.push_back({vertex(i, j), vertex(i + 1, j + 1), vertex(i + 1, j)});
      }
  }

  // What the disc mesh, shaded with `values`, draws at p: the barycentric blend of the triangle holding p
  // (between a circle's chord and its arc, the plane of the triangle inside, extended by at most a sagitta).
  Rgb interpolate(const std::vector<Rgb>& values, glm::vec2 p) const {
    const float r = glm::length(p);
    const int band =
        std::clamp(static_cast<int>(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin()) - 1, 0, rings - 1);
    float phi = atan2_poly(p.y, p.x);
    if (phi < 0.0f) phi += 2.0f * kPi;
    const int j = std::min(static_cast<int>(phi * static_cast<float>(sectors) / (2.0f * kPi)), sectors - 1);
    auto weights = [&](unsigned a, unsigned b, unsigned c) {
      const glm::vec2 pa = positions[a], pb = positions[b], pc = positions[c];
      auto cross = [](glm::vec2 u, glm::vec2 v) { return u.x * v.y - u.y * v.x; };
      const float area = cross(pb - pa, pc - pa);
      const float wb = cross(p - pa, pc - pa) / area, wc = cross(pb - pa, p - pa) / area;
      return glm::vec3(1.0f - wb - wc, wb, wc);
    };
    auto blend = [&](unsigned a, unsigned b, unsigned c, const glm::vec3& w) {
      return values[a] * w.x + values[b] * w.y + values[c] * w.z;
    };
    if (band == 0) {
      const unsigned b = vertex(1, j), c = vertex(1, j + 1);
      return blend(0u, b, c, weights(0u, b, c));
    }
    const unsigned a = vertex(band, j), b = vertex(band, j + 1), c = vertex(band + 1, j + 1), d = vertex(band + 1, j);
    const glm::vec3 w1 = weights(a, b, c), w2 = weights(a, c, d);
    const float m1 = std::min({w1.x, w1.y, w1.z}), m2 = std::min({w2.x, w2.y, w2.z});
    return m1 >= m2 ? blend(a, b, c, w1) : blend(a, c, d, w2);
  }
};

LightMesh whole_light_mesh(const Brdf& brdf, const SphereLight& light, float width, int map_size,
                           const SphereMapMeshOptions& options, std::vector<glm::vec3>* shade_later) {
  const RingFrame frame = ring_frame(light_direction(light));
  const float theta_last = last_ring_angle(frame);
  if (theta_last <= 1e-4f) {
    if (shade_later) shade_later->clear();
    return {};
  }
  return ring_mesh(brdf, light, frame, {theta_last, std::max(1, options.rings), false, options.min_segments, 0.0f},
                   width, map_size, options, nullptr, shade_later);
}

}  // namespace

LightMesh build_light_mesh(const Brdf& brdf, const SphereLight& light, float width, int map_size,
                           const SphereMapMeshOptions& options) {
  return whole_light_mesh(brdf, light, width, map_size, options, nullptr);
}

struct FastSphereMap::Impl {
  Impl(ThreadPool& p, SphereMapMeshOptions o) : pool(p), rasterizer(p), options(o) {}
  ThreadPool& pool;
  Rasterizer rasterizer;
  SphereMapMeshOptions options;
  const Brdf* measured = nullptr;  // the BRDF whose lobe width is cached
  float width = 0.1f;
  bool lobe_ends = true;  // lobe_ends_within(brdf, lobe_extent · width)
  DiscMesh disc;
  std::vector<std::vector<Rgb>> disc_values;  // each light's radiance at the disc mesh's vertices
  std::vector<LightMesh> meshes;
  // What each mesh draws, in the rasterizer's vertex formats; filled on the thread that built the mesh.
  struct DrawArrays {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec4> colours;
  };
  std::vector<DrawArrays> draws;
  std::vector<VertexArrays> batches;
  std::vector<std::uint32_t> order;      // the lights by their highlights' height in the map, bottom first
  std::vector<std::uint32_t> placement;  // the draw's batches in the order they are handed to the pool

  // Fewer lights than threads on the per-light path: each light's mesh is built first, then the vertices of
  // all of them are shaded in spans across the pool (a light's mesh shaded on one thread left the other idle).
  std::vector<std::vector<glm::vec3>> shade_later;  // per light, each vertex's shading normal
  struct VertexSpan {
    std::size_t light, begin, end;
  };
  std::vector<VertexSpan> spans;

  void prepare(std::size_t i) {
    const std::size_t n = meshes[i].positions.size();
    draws[i].positions.resize(n);
    draws[i].colours.resize(n);
    prepare(i, 0, n);
  }
  void prepare(std::size_t i, std::size_t begin, std::size_t end) {
    const LightMesh& mesh = meshes[i];
    DrawArrays& d = draws[i];
    for (std::size_t v = begin; v < end; ++v) {
      d.positions[v] = glm::vec3(mesh.positions[v], 0.0f);
      d.colours[v] = glm::vec4(mesh.radiance[v], 0.0f);  // alpha adds nothing: the clear's 1 stays
    }
  }

  // One light's share of the shared path (§3.3's mesh kept round the highlight only). The light's radiance f is
  // split as f = s + (f − s): the smooth part s = β(θ)·f, β rising smoothly from 0 at half the cap to 1 at the
  // cap θc = lobe_extent · w, goes into the disc mesh's vertices (`values`); the lobe mesh, rings out to θc (to
  // the terminator if that is nearer, and then s = 0), carries at its vertices f minus what the disc mesh draws
  // for s there (located in the disc mesh, exactly the rasterizer's interpolation). Without the split the disc
  // mesh would interpolate the peak itself and the lobe mesh could not undo the creases that leaves along the
  // disc mesh's edges (measured: 4 % of peak in the highlights, against 2.5 % with one mesh per light). The lobe
  // mesh's outer ring carries zero, so it adds nothing on its border: the map is continuous there by construction.
  LightMesh light_share(const Brdf& brdf, const SphereLight& light, std::vector<Rgb>& values, int map_size) const {
    const RingFrame frame = ring_frame(light_direction(light));
    const float theta_t = last_ring_angle(frame);
    values.assign(disc.points.size(), Rgb(0.0f));
    if (theta_t <= 1e-4f) return {};
    const float cap = options.lobe_extent * width;
    const bool whole = cap >= theta_t;
    if (!whole) {
      const float cos_start = std::cos(kBlendStart * cap), cos_cap = std::cos(cap);
      for (std::size_t v = 0; v < values.size(); ++v) {
        const float c = glm::dot(disc.reflections[v], frame.l);      // cos θ
        if (c >= cos_start) continue;                                // s = 0
        const Rgb f = sphere_radiance(brdf, light, disc.points[v]);  // 0 where unlit
        float beta = 1.0f;
        if (c > cos_cap) {
          const float t = (cap - std::acos(c)) / ((1.0f - kBlendStart) * cap);  // 1 at the start, 0 at the cap
          beta = 1.0f - t * t * (3.0f - 2.0f * t);
        }
        values[v] = f * beta;
      }
    }
    const RingPlan plan = whole ? RingPlan{theta_t, std::max(1, options.rings), false, options.min_segments, 0.0f}
                                : RingPlan{cap, std::max(1, options.lobe_rings), true, options.lobe_min_segments,
                                           options.lobe_chord_error};
    std::size_t outer = 0;
    LightMesh mesh = ring_mesh(brdf, light, frame, plan, width, map_size, options, &outer);
    if (whole) return mesh;
    for (std::size_t v = 0; v < outer; ++v) mesh.radiance[v] -= disc.interpolate(values, mesh.positions[v]);
    return mesh;
  }
};

FastSphereMap::FastSphereMap(ThreadPool& pool, SphereMapMeshOptions options)
    : impl_(std::make_unique<Impl>(pool, options)) {}
FastSphereMap::~FastSphereMap() = default;

const std::vector<LightMesh>& FastSphereMap::meshes() const {
  return impl_->meshes;
}

void FastSphereMap::render(const Brdf& brdf, std::span<const SphereLight> lights, Framebuffer& target) {
  Impl& m = *impl_;
  if (m.measured != &brdf) {
    m.width = lobe_width(brdf);
    m.lobe_ends = lobe_ends_within(brdf, m.options.lobe_extent * m.width);
    m.measured = &brdf;
  }
  const int size = target.width();
  using Path = SphereMapMeshOptions::Path;
  const bool shared =
      m.options.path == Path::kShared || (m.options.path == Path::kAuto && lights.size() >= 2 && m.lobe_ends);
  // Each light's mesh is built, shaded and converted for drawing in one work item, and drawn as one batch of
  // the draw below. Both loops hand the lights out in the order of their highlights' height in the map, bottom
  // first (the draw's placement), as the pool's threads take contiguous shares of the tiles bottom first: a
  // light's mesh is then mostly built, set up and rasterized by one thread, out of that core's cache (a core
  // reading or overwriting records the other core wrote or read waits for them; docs/performance.md has the
  // measurement). The order changes no pixel: the draw keeps the
  // lights' order. On the shared path the disc mesh, drawn first, is summed over the lights once they are
  // all done, and set up in the middle of the placement.
  const std::size_t count = lights.size();
  m.order.resize(count);
  for (std::size_t i = 0; i < count; ++i) m.order[i] = static_cast<std::uint32_t>(i);
  std::vector<float> height(count);
  for (std::size_t i = 0; i < count; ++i)
    height[i] = glm::normalize(light_direction(lights[i]) + glm::vec3(0, 0, 1)).y;  // the highlight's normal
  std::stable_sort(m.order.begin(), m.order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return height[a] < height[b]; });
  m.placement.clear();
  if (shared) {
    if (m.disc.size != size || m.disc.rings != m.options.disc_rings || m.disc.sectors != m.options.disc_sectors)
      m.disc.build(size, m.options.disc_rings, m.options.disc_sectors);
    // meshes()[0] is the disc mesh, then one lobe mesh per light.
    m.meshes.resize(count + 1);
    m.draws.resize(count + 1);
    m.disc_values.resize(count);
    m.pool.parallel_for(count, [&](std::size_t item, unsigned) {
      const std::size_t i = m.order[item];
      m.meshes[i + 1] = m.light_share(brdf, lights[i], m.disc_values[i], size);
      m.prepare(i + 1);
    });
    LightMesh& disc = m.meshes[0];
    disc.positions = m.disc.positions;
    disc.triangles = m.disc.triangles;
    disc.radiance.assign(m.disc.positions.size(), Rgb(0.0f));
    for (const std::vector<Rgb>& values : m.disc_values)  // in the lights' order: the same sums at any thread count
      for (std::size_t v = 0; v < values.size(); ++v) disc.radiance[v] += values[v];
    m.prepare(0);
    for (std::size_t item = 0; item < count; ++item) {
      if (item == count / 2) m.placement.push_back(0);
      m.placement.push_back(m.order[item] + 1);
    }
    if (count == 0) m.placement.push_back(0);
  } else if (count >= m.pool.size()) {
    m.meshes.resize(count);
    m.draws.resize(count);
    m.pool.parallel_for(count, [&](std::size_t item, unsigned) {
      const std::size_t i = m.order[item];
      m.meshes[i] = build_light_mesh(brdf, lights[i], m.width, size, m.options);
      m.prepare(i);
    });
    m.placement = m.order;
  } else {  // fewer lights than threads: see shade_later
    m.meshes.resize(count);
    m.draws.resize(count);
    m.shade_later.resize(count);
    m.pool.parallel_for(count, [&](std::size_t i, unsigned) {
      m.meshes[i] = whole_light_mesh(brdf, lights[i], m.width, size, m.options, &m.shade_later[i]);
      m.draws[i].positions.resize(m.meshes[i].positions.size());
      m.draws[i].colours.resize(m.meshes[i].positions.size());
    });
    constexpr std::size_t kSpan = 128;  // vertices per work item: lookups enough to outweigh taking the item
    m.spans.clear();
    for (std::size_t i = 0; i < count; ++i)
      for (std::size_t begin = 0, n = m.meshes[i].positions.size(); begin < n; begin += kSpan)
        m.spans.push_back({i, begin, std::min(n, begin + kSpan)});
    m.pool.parallel_for(m.spans.size(), [&](std::size_t item, unsigned) {
      const auto [i, begin, end] = m.spans[item];
      std::vector<Rgb>& radiance = m.meshes[i].radiance;
      for (std::size_t v = begin; v < end; ++v)
        radiance[v] = sphere_radiance(brdf, lights[i], SpherePoint(m.shade_later[i][v]));
      m.prepare(i, begin, end);
    });
    m.placement = m.order;
  }
  m.batches.resize(m.meshes.size());
  for (std::size_t i = 0; i < m.meshes.size(); ++i) {
    m.batches[i] = {};
    m.batches[i].positions = m.draws[i].positions;
    m.batches[i].colours = m.draws[i].colours;
    m.batches[i].triangles = m.meshes[i].triangles;
  }

  const Rasterizer::ClearValues black{RgbaF{0, 0, 0, 1}, 1.0f};
  DrawState state;  // identity matrices: disc coordinates are normalised device coordinates
  state.clamp_vertex_colour = false;
  state.blend = Blend::kAdditive;
  m.rasterizer.draw(std::span<const VertexArrays>(m.batches), state, target, &black, m.placement);
}

ImageRgbaF FastSphereMap::image(const Framebuffer& target) {
  ImageRgbaF map = target.to_image_f();
  // The lobe meshes carry differences, and where the disc mesh's interpolation overshoots a light's terminator
  // their sum can dip a hair below zero: radiance is never negative.
  for (RgbaF& p : map.pixels()) p = {std::max(p.r, 0.0f), std::max(p.g, 0.0f), std::max(p.b, 0.0f), p.a};
  extend_rim(map);
  return map;
}

Texture FastSphereMap::texture(const Framebuffer& target, ThreadPool& pool, const Rgb& tint) {
  const int size = target.width();
  std::vector<RgbaF> texels(static_cast<std::size_t>(size) * static_cast<std::size_t>(target.height()));
  constexpr int kBand = 32;
  pool.parallel_for(static_cast<std::size_t>((target.height() + kBand - 1) / kBand), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand, y1 = std::min(target.height(), y0 + kBand);
    for (int y = y0; y < y1; ++y) {
      const RgbaF* in = target.colourf_row(y);
      RgbaF* out = &texels[static_cast<std::size_t>(y) * static_cast<std::size_t>(size)];
      // As image(): radiance is never negative.
      for (int x = 0; x < size; ++x)
        out[x] = {std::max(in[x].r, 0.0f) * tint.r, std::max(in[x].g, 0.0f) * tint.g, std::max(in[x].b, 0.0f) * tint.b,
                  in[x].a};
    }
  });
  extend_rim(texels, size, true);
  // A map made from valid lights and a finite BRDF is a valid texture of its size.
  return *Texture::from_texels(size, target.height(), std::move(texels), false, "sphere map");
}

ImageRgba8 draw_mesh_overlay(const ImageRgba8& picture, std::span<const LightMesh> meshes) {
  static constexpr Rgba8 kColours[] = {
      {80, 220, 255, 200}, {255, 120, 200, 200}, {160, 255, 120, 200}, {255, 220, 90, 200}, {190, 150, 255, 200}};
  ImageRgba8 out = picture;
  const double half = 0.5 * picture.width();
  auto to_pixel = [&](const glm::vec2& p) { return glm::dvec2((p.x + 1.0) * half - 0.5, (1.0 - p.y) * half - 0.5); };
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
