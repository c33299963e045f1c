#include "core/geometry/mesh.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

namespace urushi {
namespace {

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::vec2& v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

const glm::vec3 kFallbackNormal(0.0f, 0.0f, 1.0f);

glm::vec3 normalized_or_fallback(const glm::vec3& v) {
  float length = glm::length(v);
  // A sum that cancelled out (two opposite faces) or overflowed has no meaningful direction.
  if (!(length > 0.0f) || !std::isfinite(length)) return kFallbackNormal;
  return v / length;
}

}  // namespace

void compute_normals(Mesh& mesh) {
  std::vector<glm::vec3> sums(mesh.positions.size(), glm::vec3(0.0f));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3& a = mesh.positions[t.x];
    const glm::vec3& b = mesh.positions[t.y];
    const glm::vec3& c = mesh.positions[t.z];
    // Twice the area times the unit normal: the weighting comes for free.
    glm::vec3 weighted = glm::cross(b - a, c - a);
    sums[t.x] += weighted;
    sums[t.y] += weighted;
    sums[t.z] += weighted;
  }
  mesh.normals.resize(mesh.positions.size());
  for (std::size_t i = 0; i < sums.size(); ++i) mesh.normals[i] = normalized_or_fallback(sums[i]);
}

Bounds bounds(const Mesh& mesh) {
  if (mesh.positions.empty()) return {};
  Bounds box{mesh.positions[0], mesh.positions[0]};
  for (const glm::vec3& p : mesh.positions) {
    box.min = glm::min(box.min, p);
    box.max = glm::max(box.max, p);
  }
  return box;
}

Status validate(const Mesh& mesh, std::string_view where) {
  const std::string name(where);
  const std::size_t n = mesh.positions.size();
  if (mesh.normals.size() != n) {
    return error_at(
        name, std::to_string(mesh.normals.size()) + " normals for " + std::to_string(n) + " positions (must be equal)");
  }
  if (mesh.uvs.size() != n) {
    return error_at(name,
                    std::to_string(mesh.uvs.size()) + " uvs for " + std::to_string(n) + " positions (must be equal)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(mesh.positions[i])) return error_at(name, "position " + std::to_string(i) + " is not finite");
    if (!finite(mesh.normals[i])) return error_at(name, "normal " + std::to_string(i) + " is not finite");
    if (!finite(mesh.uvs[i])) return error_at(name, "uv " + std::to_string(i) + " is not finite");
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const unsigned index = mesh.triangles[t][k];
      if (index >= n) {
        return error_at(name, "triangle " + std::to_string(t) + " index " + std::to_string(index) +
                                  " out of range (mesh has " + std::to_string(n) + " vertices)");
      }
    }
  }
  return {};
}

void transform(Mesh& mesh, const glm::mat4& matrix) {
  for (glm::vec3& p : mesh.positions) {
    glm::vec4 q = matrix * glm::vec4(p, 1.0f);
    p = (q.w == 1.0f || q.w == 0.0f) ? glm::vec3(q) : glm::vec3(q) / q.w;
  }
  // The cofactor matrix is the inverse transpose times the determinant; using it avoids dividing by a zero
  // determinant, and multiplying by the determinant's sign restores the direction the inverse would give.
  const glm::mat3 m(matrix);
  const float det = glm::determinant(m);
  glm::mat3 cofactor(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
  if (det < 0.0f) cofactor = -cofactor;
  for (glm::vec3& n : mesh.normals) n = normalized_or_fallback(cofactor * n);
  if (det < 0.0f) {
    for (glm::uvec3& t : mesh.triangles) std::swap(t.y, t.z);
  }
}

void append(Mesh& mesh, const Mesh& other) {
  assert(mesh.normals.size() == mesh.positions.size() && mesh.uvs.size() == mesh.positions.size());
  const auto offset = static_cast<unsigned>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), other.positions.begin(), other.positions.end());
  mesh.normals.insert(mesh.normals.end(), other.normals.begin(), other.normals.end());
  mesh.uvs.insert(mesh.uvs.end(), other.uvs.begin(), other.uvs.end());
  mesh.triangles.reserve(mesh.triangles.size() + other.triangles.size());
  for (const glm::uvec3& t : other.triangles) mesh.triangles.push_back(t + glm::uvec3(offset));
}

bool is_closed(const Mesh& mesh) {
  if (mesh.triangles.empty()) return false;
  // Positions to ids, exactly (seam duplicates have bit-identical positions).
  auto key = [](const glm::vec3& p) {
    std::uint32_t b[3];
    std::memcpy(b, &p, sizeof b);
    return (std::uint64_t{b[0]} * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t{b[1]} * 0xC2B2AE3D27D4EB4Full) ^
           (std::uint64_t{b[2]} * 0x165667B19E3779F9ull);
  };
  std::unordered_map<std::uint64_t, std::vector<std::pair<glm::vec3, std::uint32_t>>> buckets;
  std::vector<std::uint32_t> id(mesh.positions.size());
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    auto& bucket = buckets[key(mesh.positions[i])];
    auto it = std::find_if(bucket.begin(), bucket.end(), [&](const auto& e) { return e.first == mesh.positions[i]; });
    if (it == bucket.end()) it = bucket.insert(bucket.end(), {mesh.positions[i], next++});
    id[i] = it->second;
  }
  // Each directed edge once, and its reverse once: +1 for a→b with a < b, −1 for the other way.
  std::unordered_map<std::uint64_t, int> balance;
  std::unordered_map<std::uint64_t, int> uses;
  for (const glm::uvec3& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      std::uint32_t a = id[t[e]], b = id[t[(e + 1) % 3]];
      if (a == b) return false;  // a degenerate edge
      const int direction = a < b ? 1 : -1;
      if (a > b) std::swap(a, b);
      const std::uint64_t edge = (std::uint64_t{a} << 32) | b;
      balance[edge] += direction;
      ++uses[edge];
    }
  }
  for (const auto& [edge, count] : uses)
    if (count != 2 || balance[edge] != 0) return false;
  return true;
}

}  // namespace urushi
