#include "core/geometry/shapes.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/geometry/profile.h"

namespace urushi {
namespace {

constexpr double kPi = std::numbers::pi;

// A finite value clamped into [lo, hi]; NaN or inf falls back to `fallback` first.
double sane(double value, double fallback, double lo, double hi) {
  if (!std::isfinite(value)) value = fallback;
  return std::clamp(value, lo, std::max(lo, hi));
}

// ---------------------------------------------------------------------------------------------------------
// Bowl

// Square-ish quads at the rim: about 1.6 segments around per segment along the profile for a wan's
// proportions (rim circumference / profile length).
constexpr double kBowlAspect = 1.6;
constexpr int kMinBowlSegments = 8;
// Minimum intervals for each of the eight profile pieces (see bowl_profile); the rest are shared out.
constexpr std::array<int, 8> kBowlMinimum = {1, 1, 1, 1, 3, 4, 3, 1};
// How much of the profile's sampling follows turning angle rather than length: curved parts (the walls'
// bend, the lip's half circle, where silhouette and highlights live) get denser rings than flat ones.
constexpr double kBowlTurningShare = 0.35;

int bowl_min_profile_segments() {
  int sum = 0;
  for (int m : kBowlMinimum) sum += m;
  return sum;
}

struct BowlDims {
  double radius, height, thickness, foot_radius, foot_inner, foot_height, fullness;
  int segments, profile_segments;
};

glm::dvec2 bezier(const std::array<glm::dvec2, 4>& p, double t) {
  const double s = 1.0 - t;
  return s * s * s * p[0] + 3.0 * s * s * t * p[1] + 3.0 * s * t * t * p[2] + t * t * t * p[3];
}

glm::dvec2 bezier_tangent(const std::array<glm::dvec2, 4>& p, double t) {
  const double s = 1.0 - t;
  return 3.0 * s * s * (p[1] - p[0]) + 6.0 * s * t * (p[2] - p[1]) + 3.0 * t * t * (p[3] - p[2]);
}

std::array<glm::dvec2, 4> outer_wall(const BowlDims& d) {
  const glm::dvec2 p0(d.foot_radius, d.foot_height);
  const glm::dvec2 p3(d.radius, d.height - 0.5 * d.thickness);
  // Leaving the foot horizontally makes the inner wall (its offset) meet the flat inner floor smoothly;
  // arriving vertically makes the lip a half circle tangent to both walls.
  return {p0, p0 + glm::dvec2(d.fullness * (p3.x - p0.x), 0.0), p3 - glm::dvec2(0.0, d.fullness * (p3.y - p0.y)), p3};
}

// Smallest radius of curvature of the outer wall: the inner wall is its offset by the thickness, which
// folds over itself where the thickness exceeds that radius.
double min_curvature_radius(const std::array<glm::dvec2, 4>& p) {
  double smallest = 1e30;
  for (int i = 0; i <= 256; ++i) {
    const double t = i / 256.0;
    const double s = 1.0 - t;
    const glm::dvec2 d1 = bezier_tangent(p, t);
    const glm::dvec2 d2 = 6.0 * s * (p[2] - 2.0 * p[1] + p[0]) + 6.0 * t * (p[3] - 2.0 * p[2] + p[1]);
    const double cross = std::abs(d1.x * d2.y - d1.y * d2.x);
    const double speed = glm::length(d1);
    if (cross > 0.0) smallest = std::min(smallest, speed * speed * speed / cross);
  }
  return smallest;
}

BowlDims bowl_dims(const BowlShape& s) {
  const BowlShape defaults;
  BowlDims d{};
  d.radius = sane(s.radius, defaults.radius, 0.005, 10.0);
  d.height = sane(s.height, defaults.height, 0.2 * d.radius, 5.0 * d.radius);
  d.foot_radius = sane(s.foot_radius, defaults.foot_radius, 0.15 * d.radius, 0.85 * d.radius);
  d.foot_height = sane(s.foot_height, defaults.foot_height, 0.01 * d.height, 0.3 * d.height);
  d.foot_inner =
      d.foot_radius - sane(s.foot_thickness, defaults.foot_thickness, 0.01 * d.foot_radius, 0.6 * d.foot_radius);
  d.fullness = sane(s.fullness, defaults.fullness, 0.1, 0.9);
  d.thickness = sane(s.wall_thickness, defaults.wall_thickness, 0.002 * d.radius,
                     std::min({0.3 * (d.radius - d.foot_radius), 0.2 * (d.height - d.foot_height)}));
  d.thickness = std::min(d.thickness, 0.5 * min_curvature_radius(outer_wall(d)));
  d.segments = std::max(kMinBowlSegments, s.segments);
  d.profile_segments = std::max(bowl_min_profile_segments(), s.profile_segments);
  return d;
}

// The bowl's cross-section, counter-clockwise around the material from the centre of the underside: the
// eight pieces kBowlMinimum counts.
Profile bowl_profile(const BowlDims& d) {
  const double t = d.thickness;
  Profile p({0.0, d.foot_height});
  p.line_to({d.foot_inner, d.foot_height}, ProfileJoin::kSmooth);   // recessed underside
  p.line_to({d.foot_inner, 0.0}, ProfileJoin::kCrease);             // foot ring, inside
  p.line_to({d.foot_radius, 0.0}, ProfileJoin::kCrease);            // foot ring, sole
  p.line_to({d.foot_radius, d.foot_height}, ProfileJoin::kCrease);  // foot ring, outside
  const std::array<glm::dvec2, 4> wall = outer_wall(d);
  p.curve([wall](double u) { return bezier(wall, u); }, [wall](double u) { return bezier_tangent(wall, u); },
          ProfileJoin::kCrease);
  p.arc({d.radius - 0.5 * t, wall[3].y}, kPi, ProfileJoin::kSmooth);  // the lip
  // The inner wall is the outer wall offset inwards by the thickness, run backwards.
  auto offset = [wall, t](double u) {
    const glm::dvec2 tangent = glm::normalize(bezier_tangent(wall, 1.0 - u));
    return bezier(wall, 1.0 - u) - t * glm::dvec2(tangent.y, -tangent.x);
  };
  p.curve(
      offset, [wall](double u) { return -bezier_tangent(wall, 1.0 - u); }, ProfileJoin::kSmooth);
  p.line_to({0.0, d.foot_height + t}, ProfileJoin::kSmooth);  // inner floor
  return p;
}

std::vector<int> bowl_intervals(const Profile& profile, int total) {
  const std::size_t n = profile.piece_count();
  assert(n == kBowlMinimum.size());  // the clamped dimensions never produce a zero-length piece
  double length = 0.0, turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    length += profile.length(i);
    turning += profile.turning(i);
  }
  std::vector<int> counts(n);
  std::vector<double> share(n);
  int left = total;
  for (std::size_t i = 0; i < n; ++i) {
    counts[i] = kBowlMinimum[i];
    left -= counts[i];
    share[i] =
        ((1.0 - kBowlTurningShare) * profile.length(i) / length + kBowlTurningShare * profile.turning(i) / turning);
  }
  // Largest remainder, so the counts add up to `total` exactly and the triangle count is predictable.
  std::vector<double> remainder(n);
  int given = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double exact = share[i] * left;
    counts[i] += static_cast<int>(std::floor(exact));
    given += static_cast<int>(std::floor(exact));
    remainder[i] = exact - std::floor(exact);
  }
  for (; given < left; ++given) {
    const auto i = static_cast<std::size_t>(std::max_element(remainder.begin(), remainder.end()) - remainder.begin());
    ++counts[i];
    remainder[i] = -1.0;
  }
  return counts;
}

// ---------------------------------------------------------------------------------------------------------
// Swept shapes

int line_intervals(double length, double spacing) {
  return std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9)));
}

// Intervals per piece: flat runs by spacing, roundings by arc_segments per quarter turn (or finer if the
// rounding is big enough for spacing to ask for more).
std::vector<int> swept_intervals(const Profile& profile, double spacing, int arc_segments) {
  std::vector<int> counts(profile.piece_count());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const int by_turn = static_cast<int>(std::ceil(arc_segments * profile.turning(i) / (0.5 * kPi) - 1e-6));
    counts[i] = std::max(line_intervals(profile.length(i), spacing), by_turn);
  }
  return counts;
}

RoundedRectPath rounded_rect(double half_x, double half_z, double reference_rho, double spacing, int arc_segments) {
  RoundedRectPath path;
  path.half_x = half_x;
  path.half_z = half_z;
  path.reference_rho = reference_rho;
  path.intervals_x = 2 * line_intervals(half_x, spacing);
  path.intervals_z = line_intervals(2.0 * half_z, spacing);
  path.corner_segments = arc_segments;
  return path;
}

Mesh sweep_profile(const Profile& profile, const RoundedRectPath& path, double spacing, int arc_segments) {
  const std::vector<int> counts = swept_intervals(profile, spacing, arc_segments);
  const std::vector<ProfileStrip> strips = profile.sample(counts);
  return sweep(strips, path);
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------

BowlShape BowlShape::with_triangle_budget(std::size_t triangles) {
  const double n = static_cast<double>(triangles);
  const int ideal = static_cast<int>(std::lround(std::sqrt(n * kBowlAspect / 2.0)));
  // The count moves in steps of 2 * segments; trying a few neighbouring segment counts finds a much closer
  // fit than rounding the ideal one alone.
  BowlShape best;
  double best_error = 1e300;
  for (int segments = std::max(kMinBowlSegments, ideal - 4); segments <= std::max(kMinBowlSegments, ideal + 4);
       ++segments) {
    BowlShape shape;
    shape.segments = segments;
    shape.profile_segments =
        std::max(bowl_min_profile_segments(), static_cast<int>(std::lround(n / (2.0 * segments) + 1.0)));
    const double error = std::abs(static_cast<double>(shape.triangle_count()) - n);
    if (error < best_error) {
      best = shape;
      best_error = error;
    }
  }
  return best;
}

std::size_t BowlShape::triangle_count() const {
  const BowlDims d = bowl_dims(*this);
  return static_cast<std::size_t>(d.segments) * static_cast<std::size_t>(2 * d.profile_segments - 2);
}

Mesh make_bowl(const BowlShape& shape) {
  const BowlDims d = bowl_dims(shape);
  const Profile profile = bowl_profile(d);
  const std::vector<int> counts = bowl_intervals(profile, d.profile_segments);
  const std::vector<ProfileStrip> strips = profile.sample(counts);
  return revolve(strips, d.segments, profile.total_length());
}

BowlUvLayout bowl_uv_layout(const BowlShape& shape) {
  const Profile profile = bowl_profile(bowl_dims(shape));
  const double total = profile.total_length();
  auto v = [&](std::size_t piece) { return static_cast<float>(profile.start_arc_length(piece) / total); };
  return {v(1), v(4), v(5), v(6), v(7)};
}

BoxMeshes make_box(const BoxShape& s) {
  const BoxShape defaults;
  const double width = sane(s.width, defaults.width, 0.01, 10.0);
  const double depth = sane(s.depth, defaults.depth, 0.01, 10.0);
  const double height = sane(s.height, defaults.height, 0.01, 10.0);
  const double t = sane(s.wall_thickness, defaults.wall_thickness, 0.0005, 0.1 * std::min({width, depth, height}));
  const double e = sane(s.edge_radius, defaults.edge_radius, 0.0001, 0.4 * t);
  const double rc = sane(s.corner_radius, defaults.corner_radius, t + 2.0 * e, 0.45 * std::min(width, depth));
  const double lid_height = sane(s.lid_height, defaults.lid_height, 3.0 * t, height - 3.0 * t);
  const double gap = sane(s.lid_gap, defaults.lid_gap, 0.0, t);
  const double spacing = sane(s.spacing, defaults.spacing, 1e-4, 1.0);
  const int arcs = std::clamp(s.arc_segments, 1, 64);
  const double hx = 0.5 * width - rc, hz = 0.5 * depth - rc;

  const double rim = height - t;  // the lid's ceiling rests here
  Profile body({0.0, 0.0});
  body.line_to({rc - e, 0.0}, ProfileJoin::kSmooth, ProfileUv::kPlanar);  // bottom
  body.arc({rc - e, e}, 0.5 * kPi, ProfileJoin::kSmooth);
  body.line_to({rc, rim - e}, ProfileJoin::kSmooth);  // outer wall
  body.arc({rc - e, rim - e}, 0.5 * kPi, ProfileJoin::kSmooth);
  body.line_to({rc - t + e, rim}, ProfileJoin::kSmooth);  // rim
  body.arc({rc - t + e, rim - e}, 0.5 * kPi, ProfileJoin::kSmooth);
  body.line_to({rc - t, t + e}, ProfileJoin::kSmooth);  // inner wall
  body.arc({rc - t - e, t + e}, -0.5 * kPi, ProfileJoin::kSmooth);
  body.line_to({0.0, t}, ProfileJoin::kSmooth, ProfileUv::kPlanar);  // inner floor

  const double inner = rc + gap, outer = rc + gap + t, skirt = height - lid_height;
  Profile lid({0.0, rim});
  lid.line_to({inner - e, rim}, ProfileJoin::kSmooth, ProfileUv::kPlanar);  // ceiling
  lid.arc({inner - e, rim - e}, -0.5 * kPi, ProfileJoin::kSmooth);
  lid.line_to({inner, skirt + e}, ProfileJoin::kSmooth);  // skirt, inside
  lid.arc({inner + e, skirt + e}, 0.5 * kPi, ProfileJoin::kSmooth);
  lid.line_to({outer - e, skirt}, ProfileJoin::kSmooth);  // skirt's lower edge
  lid.arc({outer - e, skirt + e}, 0.5 * kPi, ProfileJoin::kSmooth);
  lid.line_to({outer, height - e}, ProfileJoin::kSmooth);  // skirt, outside
  lid.arc({outer - e, height - e}, 0.5 * kPi, ProfileJoin::kSmooth);
  lid.line_to({0.0, height}, ProfileJoin::kSmooth, ProfileUv::kPlanar);  // top: the makie picture

  BoxMeshes out;
  out.body = sweep_profile(body, rounded_rect(hx, hz, rc, spacing, arcs), spacing, arcs);
  out.lid = sweep_profile(lid, rounded_rect(hx, hz, outer, spacing, arcs), spacing, arcs);
  return out;
}

Mesh make_natsume(const NatsumeShape& s) {
  const NatsumeShape defaults;
  const double r = sane(s.radius, defaults.radius, 0.005, 1.0);
  const double h = sane(s.height, defaults.height, 0.005, 2.0);
  const double foot = sane(s.foot_radius, defaults.foot_radius, 0.0002, 0.3 * std::min(r, h));
  const double shoulder = sane(s.shoulder_radius, defaults.shoulder_radius, 0.0002, 0.45 * std::min(r, h));
  const double bulge = sane(s.bulge, defaults.bulge, 0.0, 0.2 * r);
  const double spacing = sane(s.spacing, defaults.spacing, 1e-4, 0.1);
  const double y0 = foot, y1 = h - shoulder;  // the wall's straight span, before the bulge
  Profile p({0.0, 0.0});
  p.line_to({r - foot, 0.0}, ProfileJoin::kSmooth);  // underside
  p.arc({r - foot, foot}, 0.5 * kPi, ProfileJoin::kSmooth);
  // The wall: rho = r + bulge·sin(pi·t), so that it leaves the foot and meets the shoulder vertically, tangent
  // to both arcs.
  p.curve([=](double t) { return glm::dvec2(r + bulge * std::sin(kPi * t), y0 + (y1 - y0) * t); },
          [=](double t) { return glm::dvec2(bulge * kPi * std::cos(kPi * t), y1 - y0); }, ProfileJoin::kSmooth);
  p.arc({r - shoulder, y1}, 0.5 * kPi, ProfileJoin::kSmooth);
  p.line_to({0.0, h}, ProfileJoin::kSmooth);  // top
  std::vector<int> intervals(p.piece_count());
  for (std::size_t i = 0; i < intervals.size(); ++i)
    intervals[i] = std::max(4, static_cast<int>(std::ceil(p.length(i) / spacing)));
  const std::vector<ProfileStrip> strips = p.sample(intervals);
  return revolve(strips, std::clamp(s.segments, 8, 4096), p.total_length());
}

Mesh make_tray(const TrayShape& s) {
  const TrayShape defaults;
  const double width = sane(s.width, defaults.width, 0.02, 10.0);
  const double depth = sane(s.depth, defaults.depth, 0.02, 10.0);
  const double height = sane(s.height, defaults.height, 0.005, 0.5 * std::min(width, depth));
  const double floor = sane(s.floor_thickness, defaults.floor_thickness, 0.0005, 0.4 * height);
  const double rim = sane(s.rim_thickness, defaults.rim_thickness, 0.0005, 0.2 * std::min(width, depth));
  const double e = sane(s.edge_radius, defaults.edge_radius, 0.0001, std::min(0.45 * rim, 0.45 * floor));
  const double fillet = sane(s.floor_fillet, defaults.floor_fillet, 0.0001,
                             std::min(height - floor - 0.5 * rim, 0.3 * std::min(width, depth)) * 0.9);
  const double rc = sane(s.corner_radius, defaults.corner_radius, rim + fillet + 1e-4, 0.45 * std::min(width, depth));
  const double spacing = sane(s.spacing, defaults.spacing, 1e-4, 1.0);
  const int arcs = std::clamp(s.arc_segments, 1, 64);

  const double lip = height - 0.5 * rim;  // centre height of the rim's rounded top
  Profile p({0.0, 0.0});
  p.line_to({rc - e, 0.0}, ProfileJoin::kSmooth, ProfileUv::kPlanar);  // bottom
  p.arc({rc - e, e}, 0.5 * kPi, ProfileJoin::kSmooth);
  p.line_to({rc, lip}, ProfileJoin::kSmooth);  // rim, outside
  p.arc({rc - 0.5 * rim, lip}, kPi, ProfileJoin::kSmooth);
  p.line_to({rc - rim, floor + fillet}, ProfileJoin::kSmooth);  // rim, inside
  p.arc({rc - rim - fillet, floor + fillet}, -0.5 * kPi, ProfileJoin::kSmooth);
  p.line_to({0.0, floor}, ProfileJoin::kSmooth, ProfileUv::kPlanar);  // floor
  return sweep_profile(p, rounded_rect(0.5 * width - rc, 0.5 * depth - rc, rc, spacing, arcs), spacing, arcs);
}

Mesh make_sphere(float radius, int segments, int rings) {
  const double r = sane(radius, 1.0, 1e-6, 1e6);
  segments = std::max(3, segments);
  rings = std::max(2, rings);
  Profile p({0.0, -r});
  p.arc({0.0, 0.0}, kPi, ProfileJoin::kSmooth);
  const std::vector<int> counts = {rings};
  std::vector<ProfileStrip> strips = p.sample(counts);
  // cos(pi/2) is not exactly 0, so the arc ends a hair off the axis; pin the north pole onto it.
  strips.front().samples.back().point = {0.0, r};
  strips.front().samples.back().normal = {0.0, 1.0};
  return revolve(strips, segments, p.total_length());
}

Mesh make_quad(float width, float height) {
  const float x = 0.5f * width, y = 0.5f * height;
  Mesh m;
  m.positions = {{-x, -y, 0.0f}, {x, -y, 0.0f}, {x, y, 0.0f}, {-x, y, 0.0f}};
  m.normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
  m.uvs = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
  m.triangles = {{0u, 1u, 2u}, {0u, 2u, 3u}};
  return m;
}

std::span<const std::string_view> builtin_shape_names() {
  static constexpr std::string_view kNames[] = {"bowl", "box", "tray", "sphere", "quad"};
  return kNames;
}

Result<Mesh> make_builtin_shape(std::string_view name) {
  if (name == "bowl") return make_bowl();
  if (name == "box") {
    BoxMeshes box = make_box();
    append(box.body, box.lid);
    return std::move(box.body);
  }
  if (name == "tray") return make_tray();
  if (name == "sphere") return make_sphere(0.06f, 64, 32);
  if (name == "quad") return make_quad(0.12f, 0.12f);
  std::string valid;
  for (std::string_view n : builtin_shape_names()) {
    if (!valid.empty()) valid.append(", ");
    valid.append(n);
  }
  std::string shown;
  for (char c : name.substr(0, 40)) shown.push_back(static_cast<unsigned char>(c) < 0x20 ? '?' : c);
  return error_at("", "unknown shape '" + shown + "' (valid shapes: " + valid + ")");
}

}  // namespace urushi
