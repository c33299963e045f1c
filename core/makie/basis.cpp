#include "core/makie/basis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace urushi {
namespace {

std::string colour_text(glm::vec3 c) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.4g, %.4g, %.4g)", c.x, c.y, c.z);
  return buffer;
}

std::string urushi_name(int l, glm::vec3 c) {
  return "urushi " + std::to_string(l + 1) + " " + colour_text(c);
}

// Eigenvalues of a symmetric 3×3 matrix by cyclic Jacobi rotations, in double: exact enough for a condition
// number and free of the branch cases of the closed-form cubic.
std::array<double, 3> symmetric_eigenvalues(const glm::dmat3& s) {
  double a[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = s[j][i];
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2]) || off == 0.0) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s_ = t * c;
        for (int k = 0; k < 3; ++k) {  // columns p, q
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s_ * akq;
          a[k][q] = s_ * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // rows p, q
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s_ * aqk;
          a[q][k] = s_ * apk + c * aqk;
        }
      }
  }
  return {a[0][0], a[1][1], a[2][2]};
}

bool valid_colour(glm::vec3 c) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(c[i]) || c[i] < 0.0f) return false;
  return c.x + c.y + c.z > 0.0f;
}

// cot(θ/2) for the angle θ between two directions: the condition number of the pair, unit-scaled.
double pair_condition(glm::dvec3 a, glm::dvec3 b) {
  const double cosine = std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0);
  if (cosine >= 1.0) return std::numeric_limits<double>::infinity();
  return std::sqrt((1.0 + cosine) / (1.0 - cosine));
}

// A unit vector orthogonal to `a` (for a one-colour basis whose metal is exactly along nothing else).
glm::dvec3 any_orthogonal(glm::dvec3 a) {
  const glm::dvec3 axis = std::abs(a.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return glm::normalize(glm::cross(a, axis));
}

}  // namespace

float condition_number(const glm::mat3& m) {
  const glm::dmat3 d(m);
  const auto e = symmetric_eigenvalues(glm::transpose(d) * d);
  const double largest = std::max({e[0], e[1], e[2]}), smallest = std::min({e[0], e[1], e[2]});
  if (!(smallest > largest * 1e-14)) return std::numeric_limits<float>::infinity();
  return static_cast<float>(std::sqrt(largest / smallest));
}

Result<MakieBasis> make_makie_basis(const MakieColours& colours, float max_condition, const std::string& where) {
  const int n = static_cast<int>(colours.urushi.size());
  if (n < 1 || n > 3) return error_at(where, "needs one to three urushi colours, got " + std::to_string(n));
  for (int l = 0; l < n; ++l)
    if (!valid_colour(colours.urushi[l]))
      return error_at(where, urushi_name(l, colours.urushi[l]) + " must be finite, not negative and not black");
  if (!valid_colour(colours.metal))
    return error_at(where, "metal " + colour_text(colours.metal) + " must be finite, not negative and not black");

  char number[32];
  auto refuse_pair = [&](double condition, const std::string& a, const std::string& b) {
    std::snprintf(number, sizeof number, "%.3g", condition);
    return error_at(where, a + " and " + b + " are too alike to separate (condition number " + number + " > " +
                               std::to_string(static_cast<int>(max_condition)) + ")");
  };

  glm::dvec3 column[3];
  for (int l = 0; l < n; ++l) column[l] = glm::dvec3(colours.urushi[l]);
  const glm::dvec3 metal(colours.metal);
  if (n == 1) {
    const double c = pair_condition(column[0], metal);
    if (!(c <= max_condition))
      return refuse_pair(c, "metal " + colour_text(colours.metal), urushi_name(0, colours.urushi[0]));
    const glm::dvec3 c1 = glm::normalize(column[0]);
    const glm::dvec3 perpendicular = metal - glm::dot(metal, c1) * c1;
    column[1] = glm::length(perpendicular) > 0 ? glm::normalize(perpendicular) : any_orthogonal(c1);
    column[2] = glm::normalize(glm::cross(c1, column[1]));
  } else if (n == 2) {
    const glm::dvec3 normal = glm::cross(glm::normalize(column[0]), glm::normalize(column[1]));
    if (glm::length(normal) > 0) {
      column[2] = glm::normalize(normal);
      if (glm::dot(column[2], metal) < 0) column[2] = -column[2];  // so that metal has m′_3 ≥ 0
    } else {
      column[2] = any_orthogonal(column[0]);  // parallel colours: refused by the condition check below
    }
  }

  glm::dmat3 a, unit;
  for (int l = 0; l < 3; ++l) {
    a[l] = column[l];
    unit[l] = glm::normalize(column[l]);
  }
  MakieBasis basis;
  basis.urushi_count = n;
  basis.condition = condition_number(glm::mat3(unit));
  if (!(basis.condition <= max_condition)) {
    // Name the two real colours whose directions are closest: they are what makes A singular.
    int best_i = 0, best_j = 1;
    double best = -2.0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (const double d = glm::dot(unit[i], unit[j]); d > best) best = d, best_i = i, best_j = j;
    if (n == 2 || n == 3)
      return refuse_pair(basis.condition, urushi_name(best_i, colours.urushi[best_i]),
                         urushi_name(best_j, colours.urushi[best_j]));
  }
  const glm::dmat3 inverse = glm::inverse(a);
  const glm::dvec3 metal_prime = inverse * metal;
  basis.columns = glm::mat3(a);
  basis.inverse = glm::mat3(inverse);
  basis.metal = colours.metal;
  basis.metal_prime = glm::vec3(metal_prime);

  // A component whose m′ is a rounding error away from zero carries no metal (the third vector of a
  // one-colour basis): its ratio would be noise over noise.
  const double largest = std::max({metal_prime.x, metal_prime.y, metal_prime.z});
  if (!(largest > 0))
    return error_at(
        where, "metal " + colour_text(colours.metal) + " has no positive component in the basis of the urushi colours");
  for (int l = 0; l < 3; ++l) {
    const bool carries_metal = metal_prime[l] > 1e-4 * largest;
    basis.used[l] = carries_metal;
    basis.inverse_metal_prime[l] = carries_metal ? static_cast<float>(1.0 / metal_prime[l]) : 0.0f;
    if (l < n && metal_prime[l] <= 0) basis.outside_cone.push_back(l);
  }
  return basis;
}

}  // namespace urushi
