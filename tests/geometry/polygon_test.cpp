#include "core/geometry/polygon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <vector>

namespace urushi {
namespace {

struct Triangulated {
  double area = 0.0;         // sum of |triangle area|
  double signed_area = 0.0;  // along the expected normal
  bool all_facing = true;
  std::size_t count = 0;
};

Triangulated triangulate(const std::vector<glm::vec3>& corners, glm::dvec3 normal) {
  std::vector<glm::uvec3> triangles;
  triangulate_polygon(corners, triangles);
  Triangulated out;
  out.count = triangles.size();
  for (const glm::uvec3& t : triangles) {
    EXPECT_LT(t.x, corners.size());
    EXPECT_LT(t.y, corners.size());
    EXPECT_LT(t.z, corners.size());
    const glm::dvec3 a(corners[t.x]), b(corners[t.y]), c(corners[t.z]);
    const glm::dvec3 n = 0.5 * glm::cross(b - a, c - a);
    out.area += glm::length(n);
    out.signed_area += glm::dot(n, normal);
    if (glm::dot(n, normal) < -1e-12) out.all_facing = false;
  }
  return out;
}

TEST(Polygon, TriangleAndFewer) {
  std::vector<glm::uvec3> triangles;
  triangulate_polygon(std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}}, triangles);
  EXPECT_TRUE(triangles.empty());
  triangulate_polygon(std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, triangles);
  ASSERT_EQ(triangles.size(), 1u);
  EXPECT_EQ(triangles[0], glm::uvec3(0, 1, 2));
}

TEST(Polygon, ConvexIsAFan) {
  std::vector<glm::vec3> hexagon;
  for (int i = 0; i < 6; ++i) hexagon.emplace_back(std::cos(i * 1.0471976f), std::sin(i * 1.0471976f), 0.0f);
  std::vector<glm::uvec3> triangles;
  triangulate_polygon(hexagon, triangles);
  ASSERT_EQ(triangles.size(), 4u);
  for (unsigned i = 0; i < 4; ++i) EXPECT_EQ(triangles[i], glm::uvec3(0, i + 1, i + 2));
}

TEST(Polygon, ConcaveKeepsAreaAndWinding) {
  // An L (area 3) starting at a corner that cannot see the whole polygon, so a fan would fold over.
  const std::vector<glm::vec3> l = {{0, 2, 0}, {0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}};
  const Triangulated t = triangulate(l, {0, 0, 1});
  EXPECT_EQ(t.count, 4u);
  EXPECT_TRUE(t.all_facing);
  EXPECT_NEAR(t.area, 3.0, 1e-6);
  EXPECT_NEAR(t.signed_area, 3.0, 1e-6);
}

TEST(Polygon, ConcaveInATiltedPlane) {
  // A comb with three teeth (area 7), rotated off every axis plane, wound the other way round.
  std::vector<glm::vec3> comb = {{0, 0, 0}, {5, 0, 0}, {5, 3, 0}, {4, 3, 0}, {4, 1, 0}, {3, 1, 0},
                                 {3, 3, 0}, {2, 3, 0}, {2, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}};
  const double area = 5.0 * 1.0 + 3.0 * (1.0 * 2.0);
  std::vector<glm::vec3> reversed(comb.rbegin(), comb.rend());
  const glm::mat4 r = glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(1, 2, 3)));
  for (glm::vec3& p : reversed) p = glm::vec3(r * glm::vec4(p, 1.0f));
  const glm::dvec3 normal = -glm::dvec3(glm::mat3(r) * glm::vec3(0, 0, 1));
  const Triangulated t = triangulate(reversed, normal);
  EXPECT_EQ(t.count, comb.size() - 2);
  EXPECT_TRUE(t.all_facing);
  EXPECT_NEAR(t.area, area, 1e-4);
}

TEST(Polygon, BadOutlinesStillGiveNMinusTwoTriangles) {
  // Self-intersecting bow tie and a collinear "polygon": no right answer, but nothing is dropped.
  for (const std::vector<glm::vec3>& p :
       {std::vector<glm::vec3>{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}},
        std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}},
        std::vector<glm::vec3>{{0, 0, 0}, {2, 0, 0}, {1, 1, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0.5f, 0}}}) {
    std::vector<glm::uvec3> triangles;
    triangulate_polygon(p, triangles);
    EXPECT_EQ(triangles.size(), p.size() - 2);
  }
}

}  // namespace
}  // namespace urushi
