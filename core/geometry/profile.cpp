#include "core/geometry/profile.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <unordered_map>

namespace urushi {
namespace {

// Dense enough that chord sums match arc length to ~1e-7 and the arc-length inversion is as accurate.
constexpr int kLengthTableSteps = 1024;

glm::dvec2 outward(glm::dvec2 tangent) {
  const double length = glm::length(tangent);
  return length > 0.0 ? glm::dvec2(tangent.y, -tangent.x) / length : glm::dvec2(0.0, 1.0);
}

// -0 and +0 compare equal but hash apart; shapes rely on welding exact duplicates, so zeros are made +0.
float canonical(double value) {
  const auto f = static_cast<float>(value);
  return f == 0.0f ? 0.0f : f;
}

glm::vec3 canonical(glm::dvec3 v) {
  return {canonical(v.x), canonical(v.y), canonical(v.z)};
}
glm::vec2 canonical(glm::dvec2 v) {
  return {canonical(v.x), canonical(v.y)};
}

class MeshBuilder {
 public:
  unsigned vertex(const glm::dvec3& position, const glm::dvec3& normal, const glm::dvec2& uv) {
    mesh_.positions.push_back(canonical(position));
    mesh_.normals.push_back(canonical(glm::normalize(normal)));
    mesh_.uvs.push_back(canonical(uv));
    return static_cast<unsigned>(mesh_.positions.size() - 1);
  }
  void triangle(unsigned a, unsigned b, unsigned c) { mesh_.triangles.emplace_back(a, b, c); }
  // Quad a-b-c-d counter-clockwise from outside.
  void quad(unsigned a, unsigned b, unsigned c, unsigned d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
  Mesh& mesh() { return mesh_; }

 private:
  Mesh mesh_;
};

// Merges vertices whose position, normal and uv are all identical and drops triangles left with a repeated
// index. Sweeps generate such duplicates on purpose — collapsed corners at rho == 0, planar seams, cap rims —
// because emitting a regular grid and welding it is far simpler than special-casing each of them.
void weld_identical(Mesh& mesh) {
  struct Key {
    float values[8];
    bool operator==(const Key& other) const { return std::memcmp(values, other.values, sizeof values) == 0; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      std::uint64_t h = 1469598103934665603ull;
      for (float f : key.values) {
        std::uint32_t bits;
        std::memcpy(&bits, &f, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
      }
      return static_cast<std::size_t>(h);
    }
  };
  std::unordered_map<Key, unsigned, KeyHash> seen;
  seen.reserve(mesh.positions.size());
  std::vector<unsigned> remap(mesh.positions.size());
  Mesh out;
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3& p = mesh.positions[i];
    const glm::vec3& n = mesh.normals[i];
    const glm::vec2& uv = mesh.uvs[i];
    const Key key{{p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y}};
    auto [it, inserted] = seen.try_emplace(key, static_cast<unsigned>(out.positions.size()));
    if (inserted) {
      out.positions.push_back(p);
      out.normals.push_back(n);
      out.uvs.push_back(uv);
    }
    remap[i] = it->second;
  }
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::uvec3 r(remap[t.x], remap[t.y], remap[t.z]);
    if (r.x != r.y && r.y != r.z && r.z != r.x) out.triangles.push_back(r);
  }
  // A vertex whose every triangle collapsed is left unused; drop it so the mesh survives an OBJ round trip
  // (which keeps only referenced vertices) unchanged.
  std::vector<unsigned> compact(out.positions.size(), 0);
  for (const glm::uvec3& t : out.triangles) compact[t.x] = compact[t.y] = compact[t.z] = 1;
  unsigned kept = 0;
  for (std::size_t i = 0; i < compact.size(); ++i) {
    if (!compact[i]) continue;
    out.positions[kept] = out.positions[i];
    out.normals[kept] = out.normals[i];
    out.uvs[kept] = out.uvs[i];
    compact[i] = kept++;
  }
  out.positions.resize(kept);
  out.normals.resize(kept);
  out.uvs.resize(kept);
  for (glm::uvec3& t : out.triangles) t = glm::uvec3(compact[t.x], compact[t.y], compact[t.z]);
  mesh = std::move(out);
}

}  // namespace

void Profile::add(Piece piece) {
  piece.lengths.resize(kLengthTableSteps + 1);
  piece.lengths[0] = 0.0;
  glm::dvec2 previous = piece.start;
  double previous_angle = 0.0;
  for (int i = 1; i <= kLengthTableSteps; ++i) {
    const double t = static_cast<double>(i) / kLengthTableSteps;
    const glm::dvec2 p = i == kLengthTableSteps ? piece.end : piece.point(t);
    piece.lengths[i] = piece.lengths[i - 1] + glm::length(p - previous);
    previous = p;
  }
  for (int i = 0; i <= kLengthTableSteps; ++i) {
    const glm::dvec2 tangent = piece.tangent(static_cast<double>(i) / kLengthTableSteps);
    const double angle = std::atan2(tangent.y, tangent.x);
    if (i > 0) {
      double turn = angle - previous_angle;
      turn -= 2.0 * std::numbers::pi * std::round(turn / (2.0 * std::numbers::pi));
      piece.turning += std::abs(turn);
    }
    previous_angle = angle;
  }
  if (piece.lengths.back() <= 0.0) return;
  end_ = piece.end;
  pieces_.push_back(std::move(piece));
}

void Profile::line_to(glm::dvec2 end, ProfileJoin join, ProfileUv uv) {
  if (end == end_) return;
  const glm::dvec2 start = end_;
  add(Piece{start,
            end,
            [start, end](double t) { return start + (end - start) * t; },
            [start, end](double) { return end - start; },
            join,
            uv,
            {},
            0.0});
}

void Profile::arc(glm::dvec2 center, double sweep, ProfileJoin join, ProfileUv uv) {
  const glm::dvec2 offset = end_ - center;
  const double radius = glm::length(offset);
  if (radius <= 0.0 || sweep == 0.0) return;
  const double a0 = std::atan2(offset.y, offset.x);
  auto point = [center, radius, a0, sweep](double t) {
    const double a = a0 + sweep * t;
    return center + radius * glm::dvec2(std::cos(a), std::sin(a));
  };
  auto tangent = [a0, sweep](double t) {
    const double a = a0 + sweep * t;
    return sweep * glm::dvec2(-std::sin(a), std::cos(a));
  };
  add(Piece{end_, point(1.0), point, tangent, join, uv, {}, 0.0});
}

void Profile::curve(std::function<glm::dvec2(double)> point, std::function<glm::dvec2(double)> tangent,
                    ProfileJoin join, ProfileUv uv) {
  const glm::dvec2 end = point(1.0);
  add(Piece{end_, end, std::move(point), std::move(tangent), join, uv, {}, 0.0});
}

double Profile::start_arc_length(std::size_t piece) const {
  double s = 0.0;
  for (std::size_t i = 0; i < piece && i < pieces_.size(); ++i) s += length(i);
  return s;
}

double Profile::total_length() const {
  return start_arc_length(pieces_.size());
}

double Profile::parameter_at(const Piece& piece, double arc_length) {
  const std::vector<double>& l = piece.lengths;
  const auto it = std::lower_bound(l.begin(), l.end(), arc_length);
  if (it == l.begin()) return 0.0;
  if (it == l.end()) return 1.0;
  const auto i = static_cast<double>(it - l.begin());
  const double before = *(it - 1);
  const double fraction = *it > before ? (arc_length - before) / (*it - before) : 0.0;
  return (i - 1.0 + fraction) / kLengthTableSteps;
}

ProfileSample Profile::at(const Piece& piece, double t) {
  const glm::dvec2 p = t <= 0.0 ? piece.start : t >= 1.0 ? piece.end : piece.point(t);
  return {p, outward(piece.tangent(t)), 0.0};
}

std::vector<ProfileStrip> Profile::sample(std::span<const int> intervals) const {
  assert(intervals.size() == pieces_.size());
  std::vector<ProfileStrip> strips;
  double s0 = 0.0;
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const Piece& piece = pieces_[i];
    const int n = std::max(1, intervals[i]);
    const double length = piece.lengths.back();
    const bool split = strips.empty() || piece.join == ProfileJoin::kCrease || piece.uv != strips.back().uv;
    if (split) {
      strips.push_back({piece.uv, {}});
      ProfileSample first = at(piece, 0.0);
      first.arc_length = s0;
      strips.back().samples.push_back(first);
    } else {
      // A smooth join shares the previous piece's last sample; average the two normals there so a slightly
      // mismatched tangent does not favour one side.
      ProfileSample& shared = strips.back().samples.back();
      shared.normal = glm::normalize(shared.normal + at(piece, 0.0).normal);
    }
    for (int k = 1; k <= n; ++k) {
      const double s = length * k / n;
      ProfileSample sample = at(piece, k == n ? 1.0 : parameter_at(piece, s));
      sample.arc_length = s0 + s;
      strips.back().samples.push_back(sample);
    }
    s0 += length;
  }
  return strips;
}

Mesh revolve(std::span<const ProfileStrip> strips, int segments, double total_length) {
  assert(segments >= 3 && total_length > 0.0);
  MeshBuilder out;
  const auto seg = static_cast<unsigned>(segments);
  std::vector<double> sines(seg), cosines(seg);
  for (unsigned j = 0; j < seg; ++j) {
    const double theta = 2.0 * std::numbers::pi * j / seg;
    sines[j] = std::sin(theta);
    cosines[j] = std::cos(theta);
  }
  for (const ProfileStrip& strip : strips) {
    const std::vector<ProfileSample>& samples = strip.samples;
    // rings[i] is the first vertex of sample i's ring: seg + 1 vertices (seam duplicated), or seg apexes.
    std::vector<unsigned> rings(samples.size());
    std::vector<bool> pole(samples.size(), false);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const ProfileSample& s = samples[i];
      const double v = s.arc_length / total_length;
      pole[i] = s.point.x == 0.0 && (i == 0 || i + 1 == samples.size());
      rings[i] = static_cast<unsigned>(out.mesh().positions.size());
      if (pole[i]) {
        for (unsigned j = 0; j < seg; ++j) {
          out.vertex({0.0, s.point.y, 0.0}, {0.0, s.normal.y, 0.0}, {(j + 0.5) / seg, v});
        }
        continue;
      }
      for (unsigned j = 0; j <= seg; ++j) {
        const unsigned a = j % seg;  // the seam repeats angle 0 exactly, so welding by position is exact
        out.vertex({s.point.x * sines[a], s.point.y, s.point.x * cosines[a]},
                   {s.normal.x * sines[a], s.normal.y, s.normal.x * cosines[a]}, {static_cast<double>(j) / seg, v});
      }
    }
    for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
      const unsigned r0 = rings[i], r1 = rings[i + 1];
      assert(!(pole[i] && pole[i + 1]));
      for (unsigned j = 0; j < seg; ++j) {
        if (pole[i]) {
          out.triangle(r0 + j, r1 + j + 1, r1 + j);
        } else if (pole[i + 1]) {
          out.triangle(r0 + j, r0 + j + 1, r1 + j);
        } else {
          out.quad(r0 + j, r0 + j + 1, r1 + j + 1, r1 + j);
        }
      }
    }
  }
  return std::move(out.mesh());
}

namespace {

struct PlanSample {
  glm::dvec2 core;    // (x, z) on the core rectangle
  glm::dvec2 normal;  // (x, z) outward
  double u;
};

// Counter-clockwise seen from +y (the same sense as revolve's angle), starting and ending at the back centre.
std::vector<PlanSample> plan_samples(const RoundedRectPath& path, std::span<const double> xs,
                                     std::span<const double> zs) {
  const int nx = path.intervals_x, nz = path.intervals_z, nc = path.corner_segments;
  const double hx = path.half_x, hz = path.half_z;
  std::vector<PlanSample> out;
  auto edge = [&](glm::dvec2 core, glm::dvec2 normal) { out.push_back({core, normal, 0.0}); };
  auto corner = [&](glm::dvec2 center, double from) {
    for (int k = 1; k < nc; ++k) {
      const double phi = from - 0.5 * std::numbers::pi * k / nc;
      out.push_back({center, {std::cos(phi), std::sin(phi)}, 0.0});
    }
  };
  const double pi = std::numbers::pi;
  for (int i = nx / 2; i >= 0; --i) edge({xs[i], -hz}, {0, -1});
  corner({-hx, -hz}, -0.5 * pi);
  for (int k = 0; k <= nz; ++k) edge({-hx, zs[k]}, {-1, 0});
  corner({-hx, hz}, pi);
  for (int i = 0; i <= nx; ++i) edge({xs[i], hz}, {0, 1});
  corner({hx, hz}, 0.5 * pi);
  for (int k = nz; k >= 0; --k) edge({hx, zs[k]}, {1, 0});
  corner({hx, -hz}, 0.0);
  for (int i = nx; i >= nx / 2; --i) edge({xs[i], -hz}, {0, -1});

  double total = 0.0;
  for (std::size_t j = 1; j < out.size(); ++j) {
    const glm::dvec2 a = out[j - 1].core + path.reference_rho * out[j - 1].normal;
    const glm::dvec2 b = out[j].core + path.reference_rho * out[j].normal;
    total += glm::length(b - a);
    out[j].u = total;
  }
  for (PlanSample& s : out) s.u = total > 0.0 ? s.u / total : 0.0;
  out.back().u = 1.0;
  return out;
}

}  // namespace

Mesh sweep(std::span<const ProfileStrip> strips, const RoundedRectPath& path) {
  assert(path.intervals_x >= 2 && path.intervals_x % 2 == 0 && path.intervals_z >= 1 && path.corner_segments >= 1);
  std::vector<double> xs(path.intervals_x + 1), zs(path.intervals_z + 1);
  for (int i = 0; i <= path.intervals_x; ++i) xs[i] = -path.half_x + 2.0 * path.half_x * i / path.intervals_x;
  for (int k = 0; k <= path.intervals_z; ++k) zs[k] = -path.half_z + 2.0 * path.half_z * k / path.intervals_z;
  const std::vector<PlanSample> plan = plan_samples(path, xs, zs);

  double wrap_begin = 0.0, wrap_end = 0.0;
  bool any_wrap = false;
  for (const ProfileStrip& strip : strips) {
    if (strip.uv != ProfileUv::kWrap) continue;
    if (!any_wrap) wrap_begin = strip.samples.front().arc_length;
    wrap_end = strip.samples.back().arc_length;
    any_wrap = true;
  }
  const double wrap_length = wrap_end > wrap_begin ? wrap_end - wrap_begin : 1.0;

  MeshBuilder out;
  for (const ProfileStrip& strip : strips) {
    double rho_max = 0.0;
    for (const ProfileSample& s : strip.samples) rho_max = std::max(rho_max, s.point.x);
    const double extent_x = path.half_x + rho_max, extent_z = path.half_z + rho_max;
    auto planar_uv = [&](double x, double z) {
      return glm::dvec2((x + extent_x) / (2.0 * extent_x), (extent_z - z) / (2.0 * extent_z));
    };
    const auto ring_size = static_cast<unsigned>(plan.size());
    std::vector<unsigned> rings;
    for (const ProfileSample& s : strip.samples) {
      rings.push_back(static_cast<unsigned>(out.mesh().positions.size()));
      const double v = (s.arc_length - wrap_begin) / wrap_length;
      for (const PlanSample& p : plan) {
        const glm::dvec2 xz = p.core + s.point.x * p.normal;
        const glm::dvec3 position(xz.x, s.point.y, xz.y);
        const glm::dvec3 normal(s.normal.x * p.normal.x, s.normal.y, s.normal.x * p.normal.y);
        const glm::dvec2 uv = strip.uv == ProfileUv::kPlanar ? planar_uv(xz.x, xz.y) : glm::dvec2(p.u, v);
        out.vertex(position, normal, uv);
      }
    }
    for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
      for (unsigned j = 0; j + 1 < ring_size; ++j) {
        out.quad(rings[i] + j, rings[i] + j + 1, rings[i + 1] + j + 1, rings[i + 1] + j);
      }
    }
    if (strip.uv != ProfileUv::kPlanar) continue;
    // Close the flat face over the core rectangle; its rim coincides with the rho == 0 ring and welds to it.
    for (const ProfileSample* s : {&strip.samples.front(), &strip.samples.back()}) {
      if (s->point.x != 0.0) continue;
      const glm::dvec3 normal(0.0, s->normal.y > 0.0 ? 1.0 : -1.0, 0.0);
      const unsigned first = static_cast<unsigned>(out.mesh().positions.size());
      for (double z : zs) {
        for (double x : xs) out.vertex({x, s->point.y, z}, normal, planar_uv(x, z));
      }
      const auto row = static_cast<unsigned>(xs.size());
      for (unsigned k = 0; k + 1 < zs.size(); ++k) {
        for (unsigned i = 0; i + 1 < row; ++i) {
          const unsigned a = first + k * row + i;  // (x_i, z_k); z grows towards the front
          if (normal.y > 0.0) {
            out.quad(a, a + row, a + row + 1, a + 1);
          } else {
            out.quad(a, a + 1, a + row + 1, a + row);
          }
        }
      }
      if (&strip.samples.front() == &strip.samples.back()) break;
    }
  }
  weld_identical(out.mesh());
  return std::move(out.mesh());
}

}  // namespace urushi
