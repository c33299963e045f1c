#include "core/geometry/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "core/geometry/flat_region.h"
#include "mesh_checks.h"

namespace urushi {
namespace {

constexpr double kPi = std::numbers::pi;

// Everything a closed, outward, well-mapped shape must satisfy.
void expect_good_solid(const Mesh& m, const std::string& name, float max_uv_step = 0.1f) {
  SCOPED_TRACE(name);
  const Status valid = validate(m, name);
  ASSERT_TRUE(valid.ok()) << valid.error().message;
  ASSERT_GT(triangle_count(m), 0u);

  const EdgeReport edges = edge_report(m);
  EXPECT_TRUE(edges.closed_manifold()) << "open " << edges.open << ", overused " << edges.overused << ", misoriented "
                                       << edges.misoriented << ", collapsed " << edges.collapsed;
  EXPECT_GT(signed_volume(m), 0.0);

  for (const glm::vec3& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
  std::size_t disagreeing = 0;
  for (const glm::uvec3& t : m.triangles) {
    const glm::dvec3 n = face_normal(m, t);
    if (glm::length(n) < 1e-14) continue;
    for (int k = 0; k < 3; ++k) {
      if (glm::dot(glm::normalize(n), glm::dvec3(m.normals[t[k]])) <= 0.0) ++disagreeing;
    }
  }
  EXPECT_EQ(disagreeing, 0u) << "vertex normals pointing against their face";

  float worst_step = 0.0f;
  for (const glm::vec2& uv : m.uvs) {
    ASSERT_GE(uv.x, 0.0f);
    ASSERT_LE(uv.x, 1.0f);
    ASSERT_GE(uv.y, 0.0f);
    ASSERT_LE(uv.y, 1.0f);
  }
  for (const glm::uvec3& t : m.triangles) {
    for (int k = 0; k < 3; ++k) worst_step = std::max(worst_step, glm::length(m.uvs[t[k]] - m.uvs[t[(k + 1) % 3]]));
  }
  EXPECT_LT(worst_step, max_uv_step) << "a triangle spans a uv seam or is badly stretched";
}

// Positions where more than one distinct normal meets: the creases.
std::vector<glm::vec3> crease_positions(const Mesh& m, float tolerance = 1e-5f) {
  std::map<std::tuple<float, float, float>, std::vector<glm::vec3>> normals;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 p = m.positions[i] + glm::vec3(0.0f);
    normals[{p.x, p.y, p.z}].push_back(m.normals[i]);
  }
  std::vector<glm::vec3> out;
  for (const auto& [p, ns] : normals) {
    for (const glm::vec3& n : ns) {
      if (glm::length(n - ns[0]) > tolerance) {
        out.emplace_back(std::get<0>(p), std::get<1>(p), std::get<2>(p));
        break;
      }
    }
  }
  return out;
}

TEST(Bowl, DefaultIsAGoodSolidOfAbout50kTriangles) {
  const BowlShape shape;
  const Mesh bowl = make_bowl(shape);
  expect_good_solid(bowl, "bowl");
  EXPECT_EQ(triangle_count(bowl), shape.triangle_count());
  EXPECT_NEAR(static_cast<double>(triangle_count(bowl)), 50'000.0, 2'500.0);
  const Bounds b = bounds(bowl);
  EXPECT_NEAR(b.min.y, 0.0f, 1e-7f);
  EXPECT_NEAR(b.max.y, shape.height, 1e-5f);
  EXPECT_NEAR(b.max.x, shape.radius, 1e-5f);
  EXPECT_NEAR(b.min.z, -shape.radius, 1e-5f);
}

TEST(Bowl, TriangleBudget) {
  for (std::size_t budget : {2'000u, 10'000u, 50'000u, 200'000u, 1'000'000u}) {
    const BowlShape shape = BowlShape::with_triangle_budget(budget);
    const Mesh bowl = make_bowl(shape);
    EXPECT_EQ(triangle_count(bowl), shape.triangle_count());
    EXPECT_NEAR(static_cast<double>(triangle_count(bowl)), static_cast<double>(budget), 0.05 * budget) << budget;
  }
  expect_good_solid(make_bowl(BowlShape::with_triangle_budget(10'000)), "bowl 10k");
}

TEST(Bowl, CreasesOnlyAtTheFoot) {
  const BowlShape shape;
  const std::vector<glm::vec3> creases = crease_positions(make_bowl(shape));
  EXPECT_FALSE(creases.empty());
  for (const glm::vec3& p : creases) ASSERT_LE(p.y, shape.foot_height + 1e-6f) << p.x << " " << p.y << " " << p.z;
}

TEST(Bowl, VIsArcLengthAlongTheProfile) {
  // Along a meridian (equal u), 3-D distance / v distance must be the same everywhere: no stretch.
  const Mesh bowl = make_bowl(BowlShape::with_triangle_budget(10'000));
  double lo = 1e30, hi = 0.0;
  for (const glm::uvec3& t : bowl.triangles) {
    for (int k = 0; k < 3; ++k) {
      const unsigned a = t[k], b = t[(k + 1) % 3];
      if (bowl.uvs[a].x != bowl.uvs[b].x || bowl.uvs[a].y == bowl.uvs[b].y) continue;
      const double ratio = glm::length(glm::dvec3(bowl.positions[a] - bowl.positions[b])) /
                           std::abs(static_cast<double>(bowl.uvs[a].y) - bowl.uvs[b].y);
      lo = std::min(lo, ratio);
      hi = std::max(hi, ratio);
    }
  }
  ASSERT_GT(hi, 0.0);
  EXPECT_LT(hi / lo, 1.02);
}

TEST(Bowl, UvLayoutIsOrdered) {
  const BowlUvLayout l = bowl_uv_layout();
  EXPECT_LT(0.0f, l.foot_ring);
  EXPECT_LT(l.foot_ring, l.outer_wall);
  EXPECT_LT(l.outer_wall, l.lip);
  EXPECT_LT(l.lip, l.inner_wall);
  EXPECT_LT(l.inner_wall, l.inner_floor);
  EXPECT_LT(l.inner_floor, 1.0f);
  // The rim vertices (top of the bowl) sit inside the lip band.
  const Mesh bowl = make_bowl();
  const Bounds b = bounds(bowl);
  for (std::size_t i = 0; i < bowl.positions.size(); ++i) {
    if (bowl.positions[i].y == b.max.y) {
      EXPECT_GT(bowl.uvs[i].y, l.lip);
      EXPECT_LT(bowl.uvs[i].y, l.inner_wall);
    }
  }
}

TEST(Bowl, OddParametersStillGiveASolid) {
  BowlShape odd;
  odd.wall_thickness = 1.0f;  // thicker than the bowl is wide
  odd.foot_radius = -3.0f;
  odd.fullness = std::nanf("");
  odd.segments = 1;
  odd.profile_segments = 0;
  expect_good_solid(make_bowl(odd), "odd bowl", 0.2f);
}

TEST(Box, BodyAndLidAreGoodSolids) {
  const BoxShape shape;
  const BoxMeshes box = make_box(shape);
  expect_good_solid(box.body, "body");
  expect_good_solid(box.lid, "lid");
  EXPECT_TRUE(crease_positions(box.body).empty());  // every edge is rounded
  EXPECT_TRUE(crease_positions(box.lid).empty());

  const Bounds body = bounds(box.body), lid = bounds(box.lid);
  EXPECT_NEAR(body.max.x - body.min.x, shape.width, 1e-5f);
  EXPECT_NEAR(body.max.z - body.min.z, shape.depth, 1e-5f);
  EXPECT_NEAR(body.min.y, 0.0f, 1e-7f);
  EXPECT_NEAR(body.max.y, shape.height - shape.wall_thickness, 1e-5f);  // the lid's ceiling rests here
  const float overhang = shape.lid_gap + shape.wall_thickness;
  EXPECT_NEAR(lid.max.x, body.max.x + overhang, 1e-5f);
  EXPECT_NEAR(lid.min.z, body.min.z - overhang, 1e-5f);
  EXPECT_NEAR(lid.max.y, shape.height, 1e-5f);
  EXPECT_NEAR(lid.min.y, shape.height - shape.lid_height, 1e-5f);
}

TEST(Box, LidTopIsPlanarOverTheUnitSquare) {
  const BoxShape shape;
  const Mesh lid = make_box(shape).lid;
  glm::vec2 lo(1.0f), hi(0.0f);
  glm::vec3 front_left(0.0f);
  glm::vec2 front_left_uv(1.0f);
  float best = 1e9f;
  for (std::size_t i = 0; i < lid.positions.size(); ++i) {
    const glm::vec3& p = lid.positions[i];
    if (p.y != shape.height || lid.normals[i] != glm::vec3(0, 1, 0)) continue;
    lo = glm::min(lo, lid.uvs[i]);
    hi = glm::max(hi, lid.uvs[i]);
    // u follows x, v follows -z: planar, so uv is an affine function of (x, z).
    const float score = p.x - p.z;
    if (score < best) {
      best = score;
      front_left = p;
      front_left_uv = lid.uvs[i];
    }
  }
  EXPECT_LT(front_left_uv.x, 0.05f);
  EXPECT_LT(front_left_uv.y, 0.05f);
  EXPECT_EQ(lo, glm::vec2(0.0f));
  EXPECT_EQ(hi, glm::vec2(1.0f));
  EXPECT_LT(front_left.x, 0.0f);
  EXPECT_GT(front_left.z, 0.0f);
}

TEST(Box, OtherSizes) {
  BoxShape tall;
  tall.width = 0.05f;
  tall.depth = 0.05f;
  tall.height = 0.2f;
  tall.corner_radius = 0.02f;
  tall.arc_segments = 2;
  const BoxMeshes box = make_box(tall);
  // Two segments per corner are coarse, so triangles are big in uv too; a seam would still show as ~1.
  expect_good_solid(box.body, "tall body", 0.5f);
  expect_good_solid(box.lid, "tall lid", 0.5f);
}

TEST(Tray, IsAGoodSolidWithAPlanarFloor) {
  const TrayShape shape;
  const Mesh tray = make_tray(shape);
  expect_good_solid(tray, "tray");
  const Bounds b = bounds(tray);
  EXPECT_NEAR(b.max.x - b.min.x, shape.width, 1e-5f);
  EXPECT_NEAR(b.max.y, shape.height, 1e-5f);
  glm::vec2 lo(1.0f), hi(0.0f);
  for (std::size_t i = 0; i < tray.positions.size(); ++i) {
    if (tray.positions[i].y == shape.floor_thickness && tray.normals[i] == glm::vec3(0, 1, 0)) {
      lo = glm::min(lo, tray.uvs[i]);
      hi = glm::max(hi, tray.uvs[i]);
    }
  }
  EXPECT_EQ(lo, glm::vec2(0.0f));
  EXPECT_EQ(hi, glm::vec2(1.0f));
}

TEST(Sphere, IsAGoodSolid) {
  const Mesh s = make_sphere(0.5f, 32, 16);
  expect_good_solid(s, "sphere", 0.1f);
  EXPECT_EQ(triangle_count(s), 32u * (2u * 16u - 2u));
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    ASSERT_NEAR(glm::length(s.positions[i]), 0.5f, 1e-6f);
    ASSERT_NEAR(glm::length(s.normals[i] - s.positions[i] / 0.5f), 0.0f, 1e-5f);
  }
}

TEST(Sphere, AreaAndVolumeConverge) {
  const double r = 2.0;
  for (auto [segments, rings, tolerance] : {std::tuple{64, 32, 0.01}, std::tuple{256, 128, 0.001}}) {
    const Mesh s = make_sphere(static_cast<float>(r), segments, rings);
    EXPECT_NEAR(surface_area(s) / (4.0 * kPi * r * r), 1.0, tolerance) << segments;
    EXPECT_NEAR(signed_volume(s) / (4.0 / 3.0 * kPi * r * r * r), 1.0, 2.0 * tolerance) << segments;
  }
}

TEST(Quad, FacesPlusZWithVZeroAtTheBottom) {
  const Mesh q = make_quad(2.0f, 1.0f);
  ASSERT_TRUE(validate(q).ok());
  ASSERT_EQ(triangle_count(q), 2u);
  for (const glm::uvec3& t : q.triangles) EXPECT_GT(face_normal(q, t).z, 0.0);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(q.normals[i], glm::vec3(0, 0, 1));
    EXPECT_EQ(q.positions[i].z, 0.0f);
    EXPECT_EQ(q.uvs[i].x, q.positions[i].x > 0.0f ? 1.0f : 0.0f);
    EXPECT_EQ(q.uvs[i].y, q.positions[i].y > 0.0f ? 1.0f : 0.0f);
  }
  EXPECT_EQ(bounds(q).max, glm::vec3(1.0f, 0.5f, 0.0f));
}

TEST(Builtin, EveryNameBuildsAValidMesh) {
  ASSERT_EQ(builtin_shape_names().size(), 5u);
  for (std::string_view name : builtin_shape_names()) {
    const Result<Mesh> m = make_builtin_shape(name);
    ASSERT_TRUE(m.ok()) << name;
    EXPECT_TRUE(validate(*m).ok()) << name;
    if (name != "quad") expect_good_solid(*m, std::string(name));
  }
  const Result<Mesh> box = make_builtin_shape("box");
  const BoxMeshes parts = make_box();
  EXPECT_EQ(triangle_count(*box), triangle_count(parts.body) + triangle_count(parts.lid));
}

TEST(Builtin, UnknownNameListsTheValidOnes) {
  const Result<Mesh> m = make_builtin_shape("teapot");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().message, "unknown shape 'teapot' (valid shapes: bowl, box, tray, sphere, quad)");
}

}  // namespace
}  // namespace urushi

namespace urushi {
namespace {

TEST(FlatRegions, TheTraysFloorIsItsMirrorFaceAndTheBowlHasNone) {
  const auto tray = flat_regions(make_tray());
  ASSERT_FALSE(tray.empty());
  const auto floor = mirror_face(tray, {0, 1, 0}, 0.2);
  ASSERT_TRUE(floor);
  // The floor's top, 5 mm up, looking up; the underside is larger but looks down.
  EXPECT_NEAR(floor->offset, 0.005f, 1e-6f);
  EXPECT_NEAR(floor->normal.y, 1.0f, 1e-6f);
  EXPECT_GT(tray[0].area, floor->area);
  EXPECT_LT(tray[0].normal.y, -0.99f);
  EXPECT_FALSE(mirror_face(flat_regions(make_bowl()), {0, 1, 0}, 0.2));
  EXPECT_FALSE(mirror_face(flat_regions(make_sphere()), {0, 1, 0}, 0.2));
  // A quad faces +z: a mirror only once it is laid down, and then its plane is where the placement puts it.
  EXPECT_FALSE(mirror_face(flat_regions(make_quad()), {0, 1, 0}, 0.2));
  const glm::mat4 laid = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0.1f, 0)) *
                         glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1, 0, 0));
  const auto quad = mirror_face(flat_regions(make_quad(), laid), {0, 1, 0}, 0.2);
  ASSERT_TRUE(quad);
  EXPECT_NEAR(quad->offset, 0.1f, 1e-6f);
  EXPECT_DOUBLE_EQ(quad->share, 1.0);
}

}  // namespace
}  // namespace urushi
