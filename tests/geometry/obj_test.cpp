#include "core/geometry/obj.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/geometry/shapes.h"
#include "mesh_checks.h"

namespace urushi {
namespace {

std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(URUSHI_FIXTURES) / "geometry" / name;
}

std::filesystem::path output(const std::string& name) {
  return std::filesystem::path(URUSHI_TEST_OUTPUT) / ("geometry_" + std::to_string(::getpid()) + "_" + name);
}

Mesh load(const std::string& name) {
  Result<Mesh> mesh = load_obj(fixture(name));
  EXPECT_TRUE(mesh.ok()) << (mesh.ok() ? "" : mesh.error().message);
  if (!mesh.ok()) return {};
  EXPECT_TRUE(validate(*mesh).ok());
  return std::move(mesh).value();
}

// The error for a bad fixture: one line, starting "<path>:<line>: ".
void expect_error(const std::string& name, int line, const std::string& words) {
  const Result<Mesh> mesh = load_obj(fixture(name));
  ASSERT_FALSE(mesh.ok()) << name;
  const std::string& message = mesh.error().message;
  const std::string prefix = fixture(name).string() + ":" + std::to_string(line) + ": ";
  EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
  EXPECT_NE(message.find(words), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message.find('\r'), std::string::npos) << message;
}

double area_along(const Mesh& mesh, glm::dvec3 normal, bool& all_facing) {
  double area = 0.0;
  all_facing = true;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 n = 0.5 * face_normal(mesh, t);
    area += glm::length(n);
    if (glm::dot(n, normal) <= 0.0) all_facing = false;
  }
  return area;
}

TEST(Obj, CubeQuadsWithSharedPositions) {
  const Mesh cube = load("cube.obj");
  EXPECT_EQ(cube.positions.size(), 24u);
  EXPECT_EQ(triangle_count(cube), 12u);
  const EdgeReport edges = edge_report(cube);
  EXPECT_TRUE(edges.closed_manifold());
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-6);
  for (const glm::uvec3& t : cube.triangles) {
    const glm::dvec3 n = glm::normalize(face_normal(cube, t));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(glm::dot(n, glm::dvec3(cube.normals[t[k]])), 1.0, 1e-6);
  }
  // Vertices follow the file's v order: the first three belong to v 1.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(cube.positions[i], glm::vec3(-0.5f, -0.5f, 0.5f));
}

TEST(Obj, EveryFaceForm) {
  const Mesh m = load("face_forms.obj");
  ASSERT_EQ(triangle_count(m), 4u);
  // (v), (v,vt), (v,vn) and (v,vt,vn) are four distinct triples for each of the three positions.
  EXPECT_EQ(m.positions.size(), 12u);
  for (const glm::uvec3& t : m.triangles) {
    EXPECT_EQ(m.positions[t.x], glm::vec3(0, 0, 0));
    EXPECT_EQ(m.positions[t.y], glm::vec3(1, 0, 0));
    EXPECT_EQ(m.positions[t.z], glm::vec3(0, 1, 0));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.normals[t[k]], glm::vec3(0, 0, 1));  // given or computed
  }
  EXPECT_EQ(m.uvs[m.triangles[0].y], glm::vec2(0, 0));  // no vt: (0,0)
  EXPECT_EQ(m.uvs[m.triangles[1].y], glm::vec2(0.75f, 0.5f));
  EXPECT_EQ(m.uvs[m.triangles[2].z], glm::vec2(0, 0));
  EXPECT_EQ(m.uvs[m.triangles[3].z], glm::vec2(0.5f, 1.0f));
}

TEST(Obj, NegativeIndicesAreRelative) {
  const Mesh m = load("negative_indices.obj");
  ASSERT_EQ(triangle_count(m), 2u);
  const glm::uvec3 a = m.triangles[0], b = m.triangles[1];
  EXPECT_EQ(m.positions[a.x], glm::vec3(0, 0, 0));
  EXPECT_EQ(m.positions[a.z], glm::vec3(0, 1, 0));
  EXPECT_EQ(m.uvs[a.y], glm::vec2(1, 0));
  EXPECT_EQ(m.positions[b.x], glm::vec3(2, 0, 0));
  EXPECT_EQ(m.positions[b.z], glm::vec3(2, 1, 0));
}

TEST(Obj, PolygonsAreTriangulatedCounterClockwise) {
  const Mesh m = load("quad_faces.obj");
  EXPECT_EQ(triangle_count(m), 2u + 3u + 4u);
  bool all_facing = false;
  const double area = area_along(m, {0, 0, 1}, all_facing);
  EXPECT_TRUE(all_facing);
  EXPECT_NEAR(area, 1.0 + 1.9 + 1.5, 1e-6);  // quad, pentagon, hexagon
  for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::length(n - glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
}

TEST(Obj, ConcavePolygonsKeepTheirArea) {
  const Mesh m = load("concave.obj");
  EXPECT_EQ(triangle_count(m), 4u + 5u);
  Mesh l = m, arrow = m;
  l.triangles.assign(m.triangles.begin(), m.triangles.begin() + 4);
  arrow.triangles.assign(m.triangles.begin() + 4, m.triangles.end());
  bool facing = false;
  EXPECT_NEAR(area_along(l, {0, 0, 1}, facing), 3.0, 1e-6);
  EXPECT_TRUE(facing);
  EXPECT_NEAR(area_along(arrow, {0, 1, 0}, facing), 2.25, 1e-6);
  EXPECT_TRUE(facing);
}

TEST(Obj, CrlfTabsAndTrailingBlanks) {
  const Mesh m = load("crlf.obj");
  ASSERT_EQ(triangle_count(m), 1u);
  EXPECT_EQ(m.positions[m.triangles[0].y], glm::vec3(1, 0, 0));
  const Result<Mesh> inline_text = parse_obj("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n", "mem.obj");
  ASSERT_TRUE(inline_text.ok());
  EXPECT_EQ(inline_text->normals[0], glm::vec3(0, 0, 1));
}

TEST(Obj, CommentsGroupsMaterialsAndExtrasAreIgnored) {
  const char* text =
      "\xEF\xBB\xBF# exported\n"
      "mtllib a.mtl\no lid\ng top\ns 1\nusemtl roiro\n"
      "v 0 0 0 1.0\n"          // w
      "v 1 0 0 0.5 0.2 0.1\n"  // vertex colour
      "v 0 1 0 # trailing comment\n"
      "vt 0.5\n"
      "vn 0 0 2\n"  // not unit: normalised
      "l 1 2\n"
      "f 1/1/1 2/1/1 3/1/1\n";
  const Result<Mesh> m = parse_obj(text, "extras.obj");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->positions.size(), 3u);
  EXPECT_EQ(m->uvs[0], glm::vec2(0.5f, 0.0f));
  EXPECT_EQ(m->normals[0], glm::vec3(0, 0, 1));
}

TEST(Obj, VerticesAreDeduplicatedByTriple) {
  // A quad as two triangles sharing v 1 and v 3 with the same vt: 4 vertices, not 6. The same position
  // with another vt is a separate vertex (a uv seam).
  const char* text =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
      "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\nf 1/5 3/3 4/4\n";
  const Result<Mesh> m = parse_obj(text, "dedup.obj");
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->positions.size(), 5u);
  EXPECT_EQ(m->triangles[0].x, m->triangles[1].x);
  EXPECT_NE(m->triangles[0].x, m->triangles[2].x);
  EXPECT_EQ(m->triangles[1].y, m->triangles[2].y);
}

TEST(Obj, MissingNormalsAreSmoothAcrossUvSeams) {
  // Two faces of a roof meeting at a ridge (v 2, v 3) that is also a uv seam: the ridge vertices must still
  // get the average of both faces, not one face's normal.
  const char* text =
      "v 0 0 0\nv 1 1 0\nv 1 1 1\nv 0 0 1\nv 2 0 0\nv 2 0 1\nvt 0 0\nvt 1 0\n"
      "f 4/1 3/1 2/1 1/1\nf 3/2 6/2 5/2 2/2\n";
  const Result<Mesh> m = parse_obj(text, "roof.obj");
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->positions.size(), 8u);
  for (std::size_t i = 0; i < m->positions.size(); ++i) {
    if (m->positions[i].y == 1.0f) {
      EXPECT_NEAR(glm::length(m->normals[i] - glm::vec3(0, 1, 0)), 0.0f, 1e-6f) << i;
    }
  }
}

TEST(Obj, BadFilesNameFileAndLine) {
  expect_error("bad_index.obj", 6, "face vertex index 9 out of range (file has 4 vertices)");
  expect_error("zero_index.obj", 5, "index 0");
  expect_error("nan_vertex.obj", 3, "not finite");
  expect_error("short_face.obj", 5, "face has 2 corners, needs at least 3");
  expect_error("garbage_number.obj", 4, "cannot parse '1,5' as a number");
  expect_error("empty.obj", 1, "no triangles");
  expect_error("no_faces.obj", 4, "no triangles");
  expect_error("bad_relative_index.obj", 5, "relative vertex index -4");
  expect_error("unknown_statement.obj", 3, "unknown statement 'vx'");
}

TEST(Obj, MoreBadInputs) {
  struct Case {
    const char* text;
    int line;
    const char* words;
  };
  const Case cases[] = {
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/2 2/1 3/1\n", 5, "texture coordinate index 2 out of range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", 4, "normal index 1 out of range (file has 0 normals)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999999\n", 4, "out of range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/\xff\n", 4, "cannot parse face corner '3/\\xff'"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/1/1/1\n", 4, "too many"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 /1\n", 4, "no vertex index"},
      {"v 0 0\n", 1, "vertex has 2 coordinates, needs 3"},
      {"v 0 0 1e39\n", 1, "out of range"},
      {"v 0 0 1e999\n", 1, "out of range"},
      {"v 0 -inf 0\n", 1, "not finite"},
      {"vn 0 0\n", 1, "normal has 2 values"},
      {"vt\n", 1, "texture coordinate has 0 values"},
      {"v 0 0 0\nv 1 0 0\n\nf 1 2\n", 4, "face has 2 corners"},
      {"curv 0 1 1 2\n", 1, "free-form geometry"},
      {"\x89PNG\r\n\x1a\n", 1, "unknown statement"},
      {"# only a comment\n\n", 2, "no triangles"},
  };
  for (const Case& c : cases) {
    const Result<Mesh> m = parse_obj(c.text, "x.obj");
    ASSERT_FALSE(m.ok()) << c.text;
    SCOPED_TRACE(c.text);
    const std::string prefix = "x.obj:" + std::to_string(c.line) + ": ";
    EXPECT_EQ(m.error().message.rfind(prefix, 0), 0u) << m.error().message;
    EXPECT_NE(m.error().message.find(c.words), std::string::npos) << m.error().message;
    EXPECT_EQ(m.error().message.find_first_of("\r\n"), std::string::npos) << m.error().message;
  }
}

TEST(Obj, MissingAndHugeFiles) {
  const Result<Mesh> missing = load_obj(fixture("no_such_file.obj"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no_such_file.obj: cannot open"), std::string::npos);

  // A sparse file reports a huge size without using the disk; the loader must refuse it before reading.
  const std::filesystem::path huge = output("huge.obj");
  { std::ofstream f(huge); }
  std::filesystem::resize_file(huge, kMaxObjFileBytes + 1);
  const Result<Mesh> big = load_obj(huge);
  std::filesystem::remove(huge);
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.error().message.find("over the 512 MB limit"), std::string::npos) << big.error().message;
  EXPECT_EQ(big.error().message.rfind(huge.string() + ": ", 0), 0u);
}

TEST(Obj, WriteThenLoadGivesTheSameMesh) {
  for (std::string_view name : builtin_shape_names()) {
    Result<Mesh> shape = make_builtin_shape(name);
    ASSERT_TRUE(shape.ok());
    const std::filesystem::path path = output(std::string(name) + ".obj");
    ASSERT_TRUE(write_obj(path, *shape).ok());
    const Result<Mesh> back = load_obj(path);
    std::filesystem::remove(path);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_TRUE(meshes_equal(*shape, *back)) << name;
  }
}

TEST(Obj, WriteRefusesInvalidMeshes) {
  Mesh m = make_quad();
  m.triangles[0].y = 7;
  const std::filesystem::path path = output("invalid.obj");
  const Status s = write_obj(path, m);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message.rfind(path.string() + ": triangle 0 index 7", 0), 0u) << s.error().message;
  EXPECT_FALSE(std::filesystem::exists(path));
}

// Large files go through the streaming buffer many times over; its speed is measured by bench/bench_obj.cpp.
TEST(Obj, LoadsALargeFileCompletely) {
  const Mesh bowl = make_bowl(BowlShape::with_triangle_budget(200'000));
  const std::filesystem::path path = output("large.obj");
  ASSERT_TRUE(write_obj(path, bowl).ok());
  const Result<Mesh> back = load_obj(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(triangle_count(*back), triangle_count(bowl));
  EXPECT_EQ(back->positions.size(), bowl.positions.size());
}

// load_obj reads a file in pieces of about a megabyte; the line count runs on across them, for an error found
// as a line is read and for a face whose index is checked only at the end, with LF or CRLF endings.
TEST(Obj, ErrorsLateInAStreamedFileNameTheirLine) {
  for (const char* end : {"\n", "\r\n"}) {
    SCOPED_TRACE(end[0] == '\r' ? "CRLF" : "LF");
    std::string head;
    int lines = 0;
    for (int i = 0; i < 200'000; ++i, ++lines) head += "v " + std::to_string(i) + " 0.25 -1.5" + end;
    for (int i = 1; i + 2 <= 200'000; i += 2, ++lines)
      head += "f " + std::to_string(i) + " " + std::to_string(i + 1) + " " + std::to_string(i + 2) + end;
    ASSERT_GT(head.size(), 3u << 20);
    const std::filesystem::path path = output("late_error.obj");
    auto load_with = [&](const std::string& last) {
      std::ofstream(path, std::ios::binary) << head << last << end << "f 1 2 3" << end;
      Result<Mesh> mesh = load_obj(path);
      std::filesystem::remove(path);
      return mesh;
    };
    const Result<Mesh> parse = load_with("f 1 2 zz");
    ASSERT_FALSE(parse.ok());
    EXPECT_EQ(parse.error().message, path.string() + ":" + std::to_string(lines + 1) +
                                         ": cannot parse face corner 'zz' (expected v, v/vt, v//vn or v/vt/vn)");
    const Result<Mesh> range = load_with("f 1 2 300000");
    ASSERT_FALSE(range.ok());
    EXPECT_EQ(range.error().message, path.string() + ":" + std::to_string(lines + 1) +
                                         ": face vertex index 300000 out of range (file has 200000 vertices)");
  }
}

}  // namespace
}  // namespace urushi
