// The watertight ray–triangle test on cases with known answers: interior, edges and vertices (inclusive),
// both faces, the t interval's ends, rays in the triangle's plane and degenerate triangles.
#include "core/raytrace/triangle.h"

#include <gtest/gtest.h>

namespace urushi {
namespace {

const glm::vec3 kP0(0, 0, 0), kP1(1, 0, 0), kP2(0, 1, 0);

bool hits(glm::vec3 origin, glm::vec3 direction, TriangleHit& hit, float t_min = 0.0f, float t_max = 1e30f) {
  Ray ray;
  ray.origin = origin;
  ray.direction = direction;
  ray.t_min = t_min;
  ray.t_max = t_max;
  return intersect_triangle(ShearedRay(ray), kP0, kP1, kP2, ray.t_max, hit);
}

TEST(Triangle, InteriorHitHasItsDistanceAndBarycentrics) {
  TriangleHit hit;
  ASSERT_TRUE(hits({0.25f, 0.5f, 2.0f}, {0, 0, -1}, hit));
  EXPECT_FLOAT_EQ(hit.t, 2.0f);
  EXPECT_FLOAT_EQ(hit.b1, 0.25f);  // weight of p1 = x
  EXPECT_FLOAT_EQ(hit.b2, 0.5f);   // weight of p2 = y
  // t is in units of the direction, whatever its length and sign of its largest component.
  ASSERT_TRUE(hits({0.25f, 0.5f, -3.0f}, {0, 0, 4}, hit));
  EXPECT_FLOAT_EQ(hit.t, 0.75f);
  // An oblique ray: from (0.25, 0.25, 1) through (0.5, 0.25, 0).
  ASSERT_TRUE(hits({0.25f, 0.25f, 1.0f}, {0.25f, 0.0f, -1.0f}, hit));
  EXPECT_FLOAT_EQ(hit.t, 1.0f);
  EXPECT_NEAR(hit.b1, 0.5f, 1e-6f);
  EXPECT_NEAR(hit.b2, 0.25f, 1e-6f);
}

TEST(Triangle, BackFacesAreHitToo) {
  TriangleHit hit;
  EXPECT_TRUE(hits({0.2f, 0.2f, -1.0f}, {0, 0, 1}, hit));
  EXPECT_FLOAT_EQ(hit.t, 1.0f);
}

TEST(Triangle, EdgesAndVerticesAreInclusive) {
  TriangleHit hit;
  for (glm::vec2 p : {glm::vec2(0.5f, 0.0f), glm::vec2(0.0f, 0.5f), glm::vec2(0.5f, 0.5f),     // the three edges
                      glm::vec2(0.0f, 0.0f), glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, 1.0f)}) {  // the vertices
    for (float dz : {-1.0f, 1.0f}) {
      EXPECT_TRUE(hits({p.x, p.y, -dz}, {0, 0, dz}, hit)) << p.x << ", " << p.y;
      EXPECT_FLOAT_EQ(hit.t, 1.0f);
    }
  }
  EXPECT_FLOAT_EQ(hit.b1 + hit.b2, 1.0f);  // the last one, at p2
}

TEST(Triangle, JustOutsideMisses) {
  TriangleHit hit;
  EXPECT_FALSE(hits({-1e-7f, 0.5f, 1.0f}, {0, 0, -1}, hit));
  EXPECT_FALSE(hits({0.5f, -1e-7f, 1.0f}, {0, 0, -1}, hit));
  EXPECT_FALSE(hits({0.5f, 0.50000006f, 1.0f}, {0, 0, -1}, hit));
  EXPECT_FALSE(hits({1.0f, 1.0f, 1.0f}, {0, 0, -1}, hit));
}

TEST(Triangle, TheIntervalIsClosed) {
  TriangleHit hit;
  EXPECT_TRUE(hits({0.2f, 0.2f, 1.0f}, {0, 0, -1}, hit, 0.0f, 1.0f));
  EXPECT_TRUE(hits({0.2f, 0.2f, 1.0f}, {0, 0, -1}, hit, 1.0f, 2.0f));
  EXPECT_FALSE(hits({0.2f, 0.2f, 1.0f}, {0, 0, -1}, hit, 0.0f, 0.999999f));
  EXPECT_FALSE(hits({0.2f, 0.2f, 1.0f}, {0, 0, -1}, hit, 1.000001f, 2.0f));
  EXPECT_FALSE(hits({0.2f, 0.2f, 1.0f}, {0, 0, 1}, hit));  // behind the origin
}

TEST(Triangle, RaysInThePlaneAndDegenerateTrianglesMiss) {
  TriangleHit hit;
  EXPECT_FALSE(hits({-1.0f, 0.2f, 0.0f}, {1, 0, 0}, hit));
  Ray ray;
  ray.origin = {0.5f, 0.0f, 1.0f};
  EXPECT_FALSE(intersect_triangle(ShearedRay(ray), kP0, kP1, glm::vec3(2, 0, 0), 1e30f, hit));  // a line
  EXPECT_FALSE(intersect_triangle(ShearedRay(ray), kP1, kP1, kP1, 1e30f, hit));                 // a point
}

// A shared edge between two triangles of a quad is hit by a ray exactly on it, whichever triangle claims it,
// at points where float rounding decides (neither coordinate a round number).
TEST(Triangle, SharedEdgeOfAQuadNeverLeaks) {
  const glm::vec3 a(-0.7f, -0.3f, 0.1f), b(0.9f, -0.2f, -0.05f), c(0.6f, 0.8f, 0.2f), d(-0.5f, 0.7f, 0.0f);
  int misses = 0;
  for (int i = 1; i < 1000; ++i) {  // not the ends a and c: those are corners of the quad, rays may pass by
    const float s = static_cast<float>(i) / 1000.0f;
    const glm::vec3 on_edge = a + s * (c - a);  // the diagonal a–c shared by (a, b, c) and (a, c, d)
    Ray ray;
    ray.origin = glm::vec3(0.31f, -0.17f, 2.0f);
    ray.direction = on_edge - ray.origin;
    const ShearedRay sheared(ray);
    TriangleHit hit;
    if (!intersect_triangle(sheared, a, b, c, 1e30f, hit) && !intersect_triangle(sheared, a, c, d, 1e30f, hit)) {
      ++misses;
    }
  }
  EXPECT_EQ(misses, 0);
}

}  // namespace
}  // namespace urushi
