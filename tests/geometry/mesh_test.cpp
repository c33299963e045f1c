#include "core/geometry/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>

#include "core/geometry/shapes.h"
#include "mesh_checks.h"

namespace urushi {
namespace {

Mesh two_triangles() {
  // A big triangle (area 2) and a small one (area 0.5) sharing vertex 0, tilted differently.
  Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 1}, {0, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  m.uvs.assign(5, glm::vec2(0.0f));
  return m;
}

TEST(Mesh, ComputeNormalsIsAreaWeighted) {
  Mesh m = two_triangles();
  compute_normals(m);
  ASSERT_EQ(m.normals.size(), 5u);
  EXPECT_NEAR(glm::length(m.normals[1] - glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(m.normals[3] - glm::vec3(1, 0, 0)), 0.0f, 1e-6f);
  // Shared vertex: 4 * (0,0,1) + 1 * (1,0,0) by doubled area.
  const glm::vec3 expected = glm::normalize(glm::vec3(1, 0, 4));
  EXPECT_NEAR(glm::length(m.normals[0] - expected), 0.0f, 1e-6f);
}

TEST(Mesh, DegenerateTrianglesContributeNothingAndLoneVerticesFaceZ) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {5, 5, 5}, {9, 9, 9}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}, {4, 4, 4}};  // a real one, a collinear one, a point
  m.uvs.assign(6, glm::vec2(0.0f));
  compute_normals(m);
  EXPECT_EQ(m.normals[0], glm::vec3(0, 0, 1));
  EXPECT_EQ(m.normals[3], glm::vec3(0, 0, 1));  // only the collinear triangle touches it
  EXPECT_EQ(m.normals[4], glm::vec3(0, 0, 1));
  EXPECT_EQ(m.normals[5], glm::vec3(0, 0, 1));  // no triangle at all
  m.positions[2] = {0, -1, 0};                  // now the real triangle faces -z
  compute_normals(m);
  EXPECT_EQ(m.normals[3], glm::vec3(0, 0, 1));
  EXPECT_EQ(m.normals[0], glm::vec3(0, 0, -1));
}

TEST(Mesh, Bounds) {
  EXPECT_EQ(bounds(Mesh{}).min, glm::vec3(0.0f));
  EXPECT_EQ(bounds(Mesh{}).max, glm::vec3(0.0f));
  const Bounds b = bounds(two_triangles());
  EXPECT_EQ(b.min, glm::vec3(0, -1, 0));
  EXPECT_EQ(b.max, glm::vec3(2, 2, 1));
}

TEST(Mesh, ValidateAcceptsGoodMeshes) {
  EXPECT_TRUE(validate(Mesh{}).ok());
  EXPECT_TRUE(validate(make_quad()).ok());
  Mesh m = two_triangles();
  compute_normals(m);
  EXPECT_TRUE(validate(m).ok());
}

TEST(Mesh, ValidateNamesTheProblem) {
  const Mesh good = make_quad();
  Mesh m = good;
  m.normals.pop_back();
  Status s = validate(m, "cup");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "cup: 3 normals for 4 positions (must be equal)");

  m = good;
  m.uvs.push_back({0, 0});
  EXPECT_FALSE(validate(m).ok());

  m = good;
  m.triangles[1].z = 4;
  s = validate(m, "cup");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "cup: triangle 1 index 4 out of range (mesh has 4 vertices)");

  m = good;
  m.positions[2].y = std::numeric_limits<float>::quiet_NaN();
  s = validate(m);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "mesh: position 2 is not finite");

  m = good;
  m.normals[0].x = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(validate(m).ok());
  m = good;
  m.uvs[3].y = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(validate(m).ok());
}

TEST(Mesh, TransformMovesPositionsAndNormals) {
  Mesh m = make_quad(2.0f, 2.0f);
  transform(m, glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)) *
                   glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(1, 0, 0)));
  // Rotating +z by 90 degrees about x gives -y.
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::length(n - glm::vec3(0, -1, 0)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(m.positions[0] - glm::vec3(0, 2, 2)), 0.0f, 1e-6f);
}

TEST(Mesh, TransformUsesInverseTransposeForNormals) {
  Mesh m = make_sphere(1.0f, 48, 24);
  const glm::vec3 scale(3.0f, 1.0f, 0.5f);
  transform(m, glm::scale(glm::mat4(1.0f), scale));
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    // The ellipsoid x^2/a^2 + ... = 1 has gradient (x/a^2, y/b^2, z/c^2).
    const glm::vec3 expected = glm::normalize(m.positions[i] / (scale * scale));
    ASSERT_NEAR(glm::length(m.normals[i] - expected), 0.0f, 1e-4f) << i;
  }
  EXPECT_GT(signed_volume(m), 0.0);
}

TEST(Mesh, MirroringKeepsTheMeshOutsideOut) {
  Mesh m = make_sphere(1.0f, 16, 8);
  const double volume = signed_volume(m);
  transform(m, glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1)));
  EXPECT_NEAR(signed_volume(m), volume, 1e-9);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_GT(glm::dot(m.normals[i], m.positions[i]), 0.99f);
  }
  for (const glm::uvec3& t : m.triangles) {
    const glm::dvec3 n = face_normal(m, t);
    if (glm::length(n) > 1e-9) {
      EXPECT_GT(glm::dot(n, glm::dvec3(m.positions[t.x])), 0.0);
    }
  }
}

TEST(Mesh, SingularTransformStaysFinite) {
  Mesh m = make_sphere(1.0f, 8, 4);
  transform(m, glm::scale(glm::mat4(1.0f), glm::vec3(1, 0, 1)));
  EXPECT_TRUE(validate(m).ok());
}

TEST(Mesh, AppendOffsetsIndices) {
  Mesh a = make_quad();
  const Mesh b = make_quad(2.0f, 2.0f);
  append(a, b);
  ASSERT_TRUE(validate(a).ok());
  EXPECT_EQ(a.positions.size(), 8u);
  EXPECT_EQ(triangle_count(a), 4u);
  EXPECT_EQ(a.triangles[2], b.triangles[0] + glm::uvec3(4));
  EXPECT_EQ(a.positions[6], b.positions[2]);
}

}  // namespace
}  // namespace urushi

namespace urushi {
namespace {

TEST(MeshClosed, BuiltInSolidsAreClosedAndAQuadIsNot) {
  EXPECT_TRUE(is_closed(make_sphere(1.0f, 32, 16))) << "seam vertices are joined by position";
  EXPECT_TRUE(is_closed(make_bowl()));
  EXPECT_TRUE(is_closed(make_tray()));
  const BoxMeshes box = make_box();
  EXPECT_TRUE(is_closed(box.body));
  EXPECT_TRUE(is_closed(box.lid));
  EXPECT_FALSE(is_closed(make_quad()));
  EXPECT_FALSE(is_closed(Mesh{}));
}

TEST(MeshClosed, AFlippedOrMissingTriangleOpensIt) {
  Mesh sphere = make_sphere(1.0f, 16, 8);
  Mesh flipped = sphere;
  std::swap(flipped.triangles[5].y, flipped.triangles[5].z);
  EXPECT_FALSE(is_closed(flipped)) << "inconsistent winding";
  Mesh holed = sphere;
  holed.triangles.erase(holed.triangles.begin() + 7);
  EXPECT_FALSE(is_closed(holed));
}

}  // namespace
}  // namespace urushi
