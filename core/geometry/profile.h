// Internal to the geometry module: the two surface generators behind shapes.h. Lacquer ware is turned on a
// lathe (bowls, cups) or built up around a rounded rectangle (boxes, trays), so every shape here is a 2-D
// cross-section profile in (rho, y) — rho the outward distance from an axis or from a core rectangle — that
// is either revolved around the y axis or swept along a rounded-rectangle path.
//
// A Profile is drawn as lines, circular arcs and curves, traversed counter-clockwise around the material's
// cross-section, so the outward normal is always the tangent turned clockwise and no per-piece orientation
// flags are needed. Pieces meet smoothly (one shared ring of vertices) or at a crease (two rings at the same
// position with their own normals); a change of uv mapping between pieces also splits the ring, since a uv
// seam needs duplicate vertices just like a crease. Each piece is sampled at equal arc-length steps so the
// arc-length uv has no stretch along the profile.
#pragma once

#include <functional>
#include <glm/glm.hpp>
#include <span>
#include <vector>

#include "core/geometry/mesh.h"

namespace urushi {

enum class ProfileJoin { kSmooth, kCrease };

// kWrap: u along the path around, v along the profile's arc length. kPlanar: a top-down (x, z) projection,
// for flat lids, floors and bottoms of swept shapes; revolve() treats every piece as kWrap.
enum class ProfileUv { kWrap, kPlanar };

struct ProfileSample {
  glm::dvec2 point;   // (rho, y)
  glm::dvec2 normal;  // unit, outward
  double arc_length;  // from the start of the profile
};

// A run of samples with no crease or uv change inside.
struct ProfileStrip {
  ProfileUv uv = ProfileUv::kWrap;
  std::vector<ProfileSample> samples;
};

class Profile {
 public:
  explicit Profile(glm::dvec2 start) : end_(start) {}

  // Each piece starts where the previous one ended; `join` says how it meets that previous piece.
  // Pieces of zero length are ignored.
  void line_to(glm::dvec2 end, ProfileJoin join, ProfileUv uv = ProfileUv::kWrap);
  // A circular arc around `center` through the current end point; `sweep` > 0 turns counter-clockwise
  // (a convex edge), < 0 clockwise (a concave fillet).
  void arc(glm::dvec2 center, double sweep, ProfileJoin join, ProfileUv uv = ProfileUv::kWrap);
  // A general curve for t in [0, 1] with point(0) at the current end; `tangent` need not be unit length.
  void curve(std::function<glm::dvec2(double)> point, std::function<glm::dvec2(double)> tangent, ProfileJoin join,
             ProfileUv uv = ProfileUv::kWrap);

  std::size_t piece_count() const { return pieces_.size(); }
  double length(std::size_t piece) const { return pieces_[piece].lengths.back(); }
  double turning(std::size_t piece) const { return pieces_[piece].turning; }  // radians, absolute
  double start_arc_length(std::size_t piece) const;
  double total_length() const;
  glm::dvec2 end() const { return end_; }

  // Samples piece i at intervals[i] >= 1 equal arc-length steps.
  std::vector<ProfileStrip> sample(std::span<const int> intervals) const;

 private:
  struct Piece {
    glm::dvec2 start, end;
    std::function<glm::dvec2(double)> point, tangent;
    ProfileJoin join;
    ProfileUv uv;
    std::vector<double> lengths;  // cumulative, at t = i / (lengths.size() - 1)
    double turning = 0.0;
  };
  void add(Piece piece);
  static ProfileSample at(const Piece& piece, double t);
  static double parameter_at(const Piece& piece, double arc_length);

  std::vector<Piece> pieces_;
  glm::dvec2 end_;
};

// Revolves the profile around +y; rho becomes the radius. u = angle / 2pi with the seam duplicated (u = 0 and
// u = 1), v = arc length / total_length. A strip that ends on the axis (rho == 0) closes with a fan whose
// apex is one vertex per segment, each at the middle of its segment's u range.
Mesh revolve(std::span<const ProfileStrip> strips, int segments, double total_length);

// The path a swept profile follows: rho is measured outward from a core rectangle of half size
// (half_x, half_z) centred on the y axis, so a constant rho traces a rounded rectangle of corner radius rho.
struct RoundedRectPath {
  double half_x = 0.0;
  double half_z = 0.0;
  double reference_rho = 0.0;  // u is arc length around the path at this rho (the outer wall)
  int intervals_x = 2;         // along each x edge; even, so the u seam sits at the back centre (-z)
  int intervals_z = 1;
  int corner_segments = 4;  // per quarter turn
};

// Sweeps the profile along the path. Wrap strips get u around the path (seam at the back centre, where a
// box is least seen) and v along the profile over the span of all wrap strips. Planar strips get u = x and
// v = -z (so the front edge is v = 0, the picture's bottom) mapped onto [0,1] over the planar strip's own
// extent. A planar strip reaching rho == 0 is closed with a flat grid over the core rectangle.
Mesh sweep(std::span<const ProfileStrip> strips, const RoundedRectPath& path);

}  // namespace urushi
