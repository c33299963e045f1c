// The triangle scene against a linear scan: the same closest t, triangle and barycentrics on random rays
// (ties at coincident triangles included), occluded() agreeing with intersect(), no leaks through closed
// meshes, and a tree that is the same node for node at any thread count.
#include "core/raytrace/bvh.h"

#include <gtest/gtest.h>

#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "core/geometry/shapes.h"
#include "core/raytrace/triangle.h"

namespace urushi {
namespace {

struct Piece {
  Mesh mesh;
  glm::mat4 model;
};

// A bowl, the box's body and lid, a sphere and — to make ties — the sphere again in exactly the same place.
std::vector<Piece> test_pieces() {
  std::vector<Piece> pieces;
  pieces.push_back({make_bowl(BowlShape::with_triangle_budget(6000)), glm::mat4(1.0f)});
  BoxMeshes box = make_box();
  const glm::mat4 box_model = glm::rotate(glm::translate(glm::mat4(1.0f), {0.15f, 0.0f, -0.05f}), 0.6f, {0, 1, 0});
  pieces.push_back({box.body, box_model});
  pieces.push_back({box.lid, glm::translate(box_model, {0.0f, 0.03f, 0.0f})});
  const glm::mat4 sphere_model = glm::scale(glm::translate(glm::mat4(1.0f), {-0.1f, 0.05f, 0.04f}), glm::vec3(0.04f));
  pieces.push_back({make_sphere(1.0f, 32, 16), sphere_model});
  pieces.push_back({make_sphere(1.0f, 32, 16), sphere_model});
  return pieces;
}

TriangleScene make_scene(const std::vector<Piece>& pieces, unsigned threads) {
  TriangleScene scene;
  for (const Piece& p : pieces) scene.add(p.mesh, p.model);
  ThreadPool pool(threads);
  scene.build(pool);
  return scene;
}

// The reference: every triangle tested in the order added, the first of equal t kept.
bool linear_scan(const std::vector<Piece>& pieces, const Ray& ray, Hit& hit) {
  const ShearedRay sheared(ray);
  bool found = false;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Mesh& mesh = pieces[i].mesh;
    auto world = [&](std::uint32_t v) {
      const glm::vec4 p = pieces[i].model * glm::vec4(mesh.positions[v], 1.0f);
      return glm::vec3(p) / p.w;
    };
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const glm::uvec3 tri = mesh.triangles[t];
      TriangleHit h;
      if (intersect_triangle(sheared, world(tri.x), world(tri.y), world(tri.z), found ? hit.t : ray.t_max, h) &&
          (!found || h.t < hit.t)) {
        hit = {h.t, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(t), h.b1, h.b2};
        found = true;
      }
    }
  }
  return found;
}

// Rays from around the scene towards points in it (most hit, some graze, some miss), some with a short t_max.
std::vector<Ray> random_rays(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> around(-0.4f, 0.4f), inside(-0.15f, 0.15f), unit(0.0f, 1.0f);
  std::vector<Ray> rays;
  for (int i = 0; i < count; ++i) {
    Ray ray;
    ray.origin = {around(rng), around(rng) + 0.1f, around(rng)};
    const glm::vec3 target(inside(rng), inside(rng) * 0.5f + 0.05f, inside(rng));
    ray.direction = target - ray.origin;
    if (i % 5 == 0) ray.t_max = unit(rng);
    if (i % 7 == 0) ray.t_min = 0.5f * unit(rng);
    rays.push_back(ray);
  }
  return rays;
}

TEST(Bvh, ClosestHitEqualsALinearScan) {
  const std::vector<Piece> pieces = test_pieces();
  const TriangleScene scene = make_scene(pieces, 2);
  int hits = 0, ties = 0;
  for (const Ray& ray : random_rays(2000, 7)) {
    Hit expected, actual;
    const bool found = linear_scan(pieces, ray, expected);
    ASSERT_EQ(scene.intersect(ray, actual), found);
    if (!found) continue;
    ++hits;
    ties += expected.instance == 3;
    ASSERT_EQ(actual.t, expected.t);
    ASSERT_EQ(actual.instance, expected.instance);
    ASSERT_EQ(actual.triangle, expected.triangle);
    ASSERT_EQ(actual.b1, expected.b1);
    ASSERT_EQ(actual.b2, expected.b2);
  }
  EXPECT_GT(hits, 600);  // the rays do test something
  EXPECT_GT(ties, 50);   // and the coincident spheres are hit: instance 3 wins every tie with instance 4
}

// A soup of tiny flakes, as nashiji will be: overlapping, coincident (every 50th repeats its predecessor) and
// degenerate triangles (every 97th is a line), against the linear scan.
TEST(Bvh, AFlakeSoupEqualsALinearScan) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<float> slab(-0.05f, 0.05f), flake(-0.0008f, 0.0008f);
  Piece soup{Mesh{}, glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(0, 0, 1))};
  for (int i = 0; i < 20000; ++i) {
    const glm::vec3 centre(slab(rng), 0.1f * slab(rng), slab(rng));
    const auto base = static_cast<std::uint32_t>(soup.mesh.positions.size());
    if (i % 50 == 49) {
      for (int k = 0; k < 3; ++k) soup.mesh.positions.push_back(soup.mesh.positions[base - 3 + k]);
    } else {
      for (int k = 0; k < 3; ++k) soup.mesh.positions.push_back(centre + glm::vec3(flake(rng), flake(rng), flake(rng)));
      if (i % 97 == 0) soup.mesh.positions.back() = 0.5f * (soup.mesh.positions[base] + soup.mesh.positions[base + 1]);
    }
    soup.mesh.triangles.push_back({base, base + 1, base + 2});
  }
  soup.mesh.normals.assign(soup.mesh.positions.size(), glm::vec3(0, 1, 0));
  soup.mesh.uvs.assign(soup.mesh.positions.size(), glm::vec2(0.0f));
  const std::vector<Piece> pieces = {soup};
  const TriangleScene scene = make_scene(pieces, 3);
  std::uniform_real_distribution<float> around(-0.04f, 0.04f);
  int hits = 0;
  for (int i = 0; i < 400; ++i) {
    Ray ray;
    ray.origin = {around(rng), 0.1f, around(rng)};
    ray.direction = glm::vec3(0.3f * around(rng), -0.1f, 0.3f * around(rng));
    Hit expected, actual;
    const bool found = linear_scan(pieces, ray, expected);
    ASSERT_EQ(scene.intersect(ray, actual), found);
    ASSERT_EQ(scene.occluded(ray), found);
    if (!found) continue;
    ++hits;
    ASSERT_EQ(actual.t, expected.t);
    ASSERT_EQ(actual.triangle, expected.triangle);
  }
  EXPECT_GT(hits, 100);
}

TEST(Bvh, OccludedAgreesWithIntersect) {
  const TriangleScene scene = make_scene(test_pieces(), 2);
  int blocked = 0, free = 0;
  for (const Ray& ray : random_rays(3000, 11)) {
    Hit hit;
    const bool any = scene.intersect(ray, hit);
    ASSERT_EQ(scene.occluded(ray), any);
    any ? ++blocked : ++free;
  }
  EXPECT_GT(blocked, 500);
  EXPECT_GT(free, 500);
}

// Rays through the vertices and edge midpoints of a coarse, turned sphere — where a non-watertight test leaks
// — and through random points inside it, from outside and from inside: every one must hit. (Möller–Trumbore
// misses about 130 of these 8224 rays.)
TEST(Bvh, NoRayLeaksThroughAClosedMesh) {
  const Mesh sphere = make_sphere(1.0f, 24, 12);
  ASSERT_TRUE(is_closed(sphere));
  const glm::mat4 model =
      glm::rotate(glm::scale(glm::translate(glm::mat4(1.0f), {0.3f, 0.7f, -0.2f}), glm::vec3(0.37f)), 0.4f,
                  glm::normalize(glm::vec3(1, 2, 3)));
  TriangleScene scene;
  scene.add(sphere, model);
  ThreadPool pool(1);
  scene.build(pool);
  auto world = [&](glm::vec3 p) { return glm::vec3(model * glm::vec4(p, 1.0f)); };
  std::vector<glm::vec3> targets;
  for (const glm::uvec3& t : sphere.triangles) {
    const glm::vec3 a = sphere.positions[t.x], b = sphere.positions[t.y], c = sphere.positions[t.z];
    for (glm::vec3 p : {a, (a + b) * 0.5f, (b + c) * 0.5f, (c + a) * 0.5f}) targets.push_back(world(p));
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> cube(-1.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) targets.push_back(world(0.5f * glm::vec3(cube(rng), cube(rng), cube(rng))));

  int leaks_in = 0, leaks_out = 0;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const glm::vec3 inner = world(0.3f * glm::vec3(cube(rng), cube(rng), cube(rng)));
    // From outside, on the line from `inner` through the target: the ray crosses the surface at the target (a
    // vertex or an edge) on its way in, never grazing it.
    Ray in;
    in.origin = inner + 2.0f * glm::normalize(targets[i] - inner);
    in.direction = inner - in.origin;
    Hit hit;
    leaks_in += !scene.intersect(in, hit) || !scene.occluded(in);
    // From inside, through the target.
    Ray out;
    out.origin = inner;
    out.direction = targets[i] - inner;
    leaks_out += !scene.intersect(out, hit) || !scene.occluded(out);
  }
  EXPECT_EQ(leaks_in, 0) << "of " << targets.size();
  EXPECT_EQ(leaks_out, 0) << "of " << targets.size();
}

TEST(Bvh, TheTreeIsTheSameAtAnyThreadCountAndOnRebuild) {
  const std::vector<Piece> pieces = test_pieces();
  TriangleScene one = make_scene(pieces, 1);
  const TriangleScene three = make_scene(pieces, 3);
  ASSERT_GT(one.nodes().size(), 500u);
  ASSERT_EQ(one.nodes().size(), three.nodes().size());
  EXPECT_EQ(std::memcmp(one.nodes().data(), three.nodes().data(), one.nodes().size_bytes()), 0);
  std::vector<Bvh4Node> before(one.nodes().begin(), one.nodes().end());
  ThreadPool pool(2);
  one.build(pool);
  ASSERT_EQ(one.nodes().size(), before.size());
  EXPECT_EQ(std::memcmp(one.nodes().data(), before.data(), one.nodes().size_bytes()), 0);
}

TEST(Bvh, TreeIsSoundAndCompact) {
  const TriangleScene scene = make_scene(test_pieces(), 2);
  // Every triangle is in exactly one leaf, every node is reached once, and each node's boxes lie inside the
  // box its parent keeps for it.
  std::vector<int> seen(scene.triangle_count(), 0), reached(scene.nodes().size(), 0);
  const auto nodes = scene.nodes();
  reached[0] = 1;
  for (const Bvh4Node& node : nodes) {
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t link = node.child[k];
      if (link == kBvh4Empty) continue;
      if (link & kBvh4Leaf) {
        const std::uint32_t first = link & (kBvh4MaxTriangles - 1), count = ((link >> 28) & 3u) + 1;
        for (std::uint32_t t = first; t < first + count; ++t) ++seen.at(t);
        continue;
      }
      ASSERT_LT(link, nodes.size());
      ++reached[link];
      const Bvh4Node& c = nodes[link];
      for (int j = 0; j < 4; ++j) {
        if (c.child[j] == kBvh4Empty) continue;
        EXPECT_GE(c.lower_x[j], node.lower_x[k]);
        EXPECT_GE(c.lower_y[j], node.lower_y[k]);
        EXPECT_GE(c.lower_z[j], node.lower_z[k]);
        EXPECT_LE(c.upper_x[j], node.upper_x[k]);
        EXPECT_LE(c.upper_y[j], node.upper_y[k]);
        EXPECT_LE(c.upper_z[j], node.upper_z[k]);
      }
    }
  }
  for (int s : seen) ASSERT_EQ(s, 1);
  for (int r : reached) ASSERT_EQ(r, 1);
  const double bytes_per_triangle = static_cast<double>(scene.memory_bytes()) / scene.triangle_count();
  EXPECT_LT(bytes_per_triangle, 80.0);  // the figure bvh.h promises
}

TEST(Bvh, EmptySceneAndEmptyIntervalHitNothing) {
  TriangleScene empty;
  ThreadPool pool(1);
  empty.build(pool);
  Hit hit;
  EXPECT_FALSE(empty.intersect(Ray{}, hit));
  EXPECT_FALSE(empty.occluded(Ray{}));

  TriangleScene scene;
  scene.add(make_quad(), glm::mat4(1.0f));
  scene.build(pool);
  Ray ray;
  ray.origin = {0.1f, 0.1f, 1.0f};
  ASSERT_TRUE(scene.intersect(ray, hit));
  EXPECT_FLOAT_EQ(hit.t, 1.0f);
  ray.t_max = 0.5f;
  EXPECT_FALSE(scene.intersect(ray, hit));
  EXPECT_FALSE(scene.occluded(ray));
}

}  // namespace
}  // namespace urushi
