// The ray–flake tests of core/nashiji/superellipsoid.h against answers found independently: the closed-form
// quadratic of an ellipsoid (e1 = e2 = 1); for thin, sharp flakes (e 0.05…1, c/a 0.01…0.1) a brute-force
// reference in double — the sign of F itself sampled densely along the ray, then bisection — on thousands of
// random rays aimed at the whole flake, at its rim, grazing its faces and tangent to it within a set depth;
// the normal against a finite-difference gradient of F; the classic solver, Newton on F from the box entry in
// float, which misses hits on the same rays (so the comparison can fail); the platelet approximation against
// the outline and against the exact flake; rays through the axes' planes, the edges and the corners.
#include "core/nashiji/superellipsoid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace urushi {
namespace {

constexpr double kWidth = 1e-4;  // a, metres: a large nashiji flake

Ray make_ray(glm::vec3 origin, glm::vec3 direction, float t_min = 0.0f,
             float t_max = std::numeric_limits<float>::infinity()) {
  Ray ray;
  ray.origin = origin;
  ray.direction = direction;
  ray.t_min = t_min;
  ray.t_max = t_max;
  return ray;
}

// F as the paper's superquadric writes it, in double, sharing no code with the solver.
double reference_f(const Superellipsoid& flake, glm::dvec3 p) {
  const double e1 = flake.shape.e1, e2 = flake.shape.e2;
  const double u = std::fabs(p.x / flake.half_axes.x), v = std::fabs(p.y / flake.half_axes.y),
               w = std::fabs(p.z / flake.half_axes.z);
  return std::pow(std::pow(u, 2.0 / e2) + std::pow(v, 2.0 / e2), e2 / e1) + std::pow(w, 2.0 / e1);
}

double reference_gauge(const Superellipsoid& flake, glm::dvec3 p) {
  return std::pow(reference_f(flake, p), 0.5 * flake.shape.e1);
}

// The ray's segment inside the bounding box, in double; false if none.
bool box_segment(const Superellipsoid& flake, const Ray& ray, double& t0, double& t1) {
  t0 = ray.t_min;
  t1 = ray.t_max;
  for (int i = 0; i < 3; ++i) {
    const double o = ray.origin[i], d = ray.direction[i], h = flake.half_axes[i];
    if (d == 0.0) {
      if (std::fabs(o) > h) return false;
      continue;
    }
    double n = (-h - o) / d, f = (h - o) / d;
    if (n > f) std::swap(n, f);
    t0 = std::max(t0, n);
    t1 = std::min(t1, f);
  }
  return t0 <= t1;
}

struct ReferenceHit {
  bool hit = false;
  double t = 0.0;
  double min_gauge = 1e30;  // the least N found along the ray: how clear the decision is
};

// Brute force for rays starting outside the flake: the sign of F − 1 at 4096 points of the box segment; the
// first inside sample brackets the root for bisection. When no sample is inside, the least sample's
// neighbourhood is searched by golden section for a minimum below 1 — the only assumption, that F is unimodal
// within 1/4096 of the segment, far weaker than the solver's convexity.
ReferenceHit reference_intersect(const Superellipsoid& flake, const Ray& ray) {
  ReferenceHit ref;
  double t0, t1;
  if (!box_segment(flake, ray, t0, t1)) return ref;
  const glm::dvec3 o(ray.origin), d(ray.direction);
  auto f = [&](double t) { return reference_f(flake, o + t * d); };
  constexpr int kSamples = 4096;
  const double dt = (t1 - t0) / kSamples;
  int first_inside = -1, least = 0;
  double least_f = 1e300;
  for (int i = 0; i <= kSamples; ++i) {
    const double fi = f(t0 + i * dt);
    if (fi < least_f) least_f = fi, least = i;
    if (fi <= 1.0 && first_inside < 0) first_inside = i;
  }
  double lo, hi;
  if (first_inside == 0) {
    ref.hit = true;
    ref.t = t0;
    ref.min_gauge = std::pow(least_f, 0.5 * flake.shape.e1);
    return ref;
  }
  if (first_inside > 0) {
    lo = t0 + (first_inside - 1) * dt;
    hi = t0 + first_inside * dt;
  } else {
    double a = t0 + std::max(0, least - 1) * dt, b = t0 + std::min(kSamples, least + 1) * dt;
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int k = 0; k < 200 && b - a > 1e-18 * (std::fabs(a) + std::fabs(b)); ++k) {
      const double c = b - r * (b - a), e = a + r * (b - a);
      if (f(c) < f(e))
        b = e;
      else
        a = c;
    }
    const double t_least = 0.5 * (a + b);
    least_f = std::min(least_f, f(t_least));
    ref.min_gauge = std::pow(least_f, 0.5 * flake.shape.e1);
    if (f(t_least) > 1.0) return ref;
    lo = t0 + std::max(0, least - 1) * dt;
    hi = t_least;
  }
  ref.min_gauge = std::min(ref.min_gauge, std::pow(least_f, 0.5 * flake.shape.e1));
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (f(mid) <= 1.0 ? hi : lo) = mid;
  }
  ref.hit = true;
  ref.t = hi;
  return ref;
}

// The classic solver the exact test replaces: Newton on F − 1 from the box entry, in the tracer's float, a
// fixed budget of steps, accepting |F − 1| < 1e-6 inside the box. Kept here only to show that the random rays
// below tell solvers apart. (F is convex too, so in exact arithmetic this iteration would also be monotone;
// what defeats it is F's conditioning: F − 1 ≈ (2/e1)·(N − 1) near the surface and F ~ 2^(e2/e1) at the
// box's corners, so its steps crawl and its residual drowns in float rounding for small e1.)
template <typename Real>
bool naive_newton(const Superellipsoid& flake, const Ray& ray, double& t_hit, int budget = 20) {
  using Vec = glm::vec<3, Real>;
  double t0_box, t1_box;
  if (!box_segment(flake, ray, t0_box, t1_box)) return false;
  const Real t0 = static_cast<Real>(t0_box), t1 = static_cast<Real>(t1_box);
  const Real e1 = flake.shape.e1, e2 = flake.shape.e2, p1 = Real(2) / e1, p2 = Real(2) / e2;
  const Vec axes(flake.half_axes);
  const Vec o = Vec(ray.origin) / axes, d = Vec(ray.direction) / axes;
  Real t = t0;
  for (int i = 0; i < budget; ++i) {
    const Vec p = o + t * d;
    const Real au = std::fabs(p.x), av = std::fabs(p.y), aw = std::fabs(p.z);
    const Real s = std::pow(au, p2) + std::pow(av, p2);
    const Real value = std::pow(s, e2 / e1) + std::pow(aw, p1);
    if (std::fabs(value - Real(1)) < Real(1e-6)) {
      t_hit = t;
      return t >= t0 && t <= t1;
    }
    const Real ds = p2 * (std::copysign(std::pow(au, p2 - Real(1)), p.x) * d.x +
                          std::copysign(std::pow(av, p2 - Real(1)), p.y) * d.y);
    const Real slope = (s > Real(0) ? (e2 / e1) * std::pow(s, e2 / e1 - Real(1)) * ds : Real(0)) +
                       p1 * std::copysign(std::pow(aw, p1 - Real(1)), p.z) * d.z;
    if (slope == Real(0)) return false;
    t -= (value - Real(1)) / slope;
  }
  return false;
}

// The other classic: march in fixed steps along the box segment for a sign change of F − 1, then bisect.
bool naive_march(const Superellipsoid& flake, const Ray& ray, double& t_hit, int steps = 64) {
  double t0, t1;
  if (!box_segment(flake, ray, t0, t1)) return false;
  const glm::dvec3 o(ray.origin), d(ray.direction);
  for (int i = 0; i <= steps; ++i) {
    const double t = t0 + (t1 - t0) * i / steps;
    if (reference_f(flake, o + t * d) <= 1.0) {
      double lo = i == 0 ? t : t0 + (t1 - t0) * (i - 1) / steps, hi = t;
      for (int k = 0; k < 60 && i > 0; ++k) {
        const double mid = 0.5 * (lo + hi);
        (reference_f(flake, o + mid * d) <= 1.0 ? hi : lo) = mid;
      }
      t_hit = hi;
      return true;
    }
  }
  return false;
}

// The outward normal as the normalised central-difference gradient of N (in double, at the hit point).
glm::dvec3 finite_difference_normal(const Superellipsoid& flake, glm::dvec3 p) {
  glm::dvec3 gradient;
  for (int i = 0; i < 3; ++i) {
    glm::dvec3 step(0.0);
    step[i] = 1e-7 * flake.half_axes[i];
    gradient[i] = (reference_gauge(flake, p + step) - reference_gauge(flake, p - step)) / (2.0 * step[i]);
  }
  return glm::normalize(gradient);
}

// Random flakes and rays: three families of rays, all starting outside the box at ~3a, with direction lengths
// from 0.5 to 2 (t is in units of the direction).
struct Case {
  Superellipsoid flake;
  Ray ray;
  int family;  // 0: anywhere through the box; 1: through the rim; 2: grazing a face; 3: tangent
};

std::vector<Case> random_cases(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  std::vector<Case> cases;
  for (int i = 0; i < count; ++i) {
    Case c;
    c.family = i % 4;
    const double a = kWidth, b = kWidth * uniform(0.5, 1.0),
                 thickness = a * std::exp(uniform(std::log(0.01), std::log(0.1)));
    c.flake.half_axes = glm::vec3(glm::dvec3(a, b, thickness));
    c.flake.shape.e1 = static_cast<float>(std::exp(uniform(std::log(0.05), 0.0)));
    c.flake.shape.e2 = static_cast<float>(std::exp(uniform(std::log(0.05), 0.0)));
    glm::dvec3 target, direction;
    const double phi = uniform(0.0, 2.0 * std::numbers::pi);
    if (c.family == 0) {
      target = glm::dvec3(uniform(-1.1, 1.1) * a, uniform(-1.1, 1.1) * b, uniform(-1.1, 1.1) * thickness);
      const double z = uniform(-1.0, 1.0), r = std::sqrt(1.0 - z * z);
      direction = {r * std::cos(phi), r * std::sin(phi), z};
    } else if (c.family == 3) {
      // Tangent to the level set N = 1 ± δ (N is homogeneous: the scaled copy (1 ± δ)·p of a surface point p
      // has the same tangent plane direction), so the ray's least N is exactly 1 ± δ: rays that dip into the
      // flake, or pass it, by a controlled depth — at the rim for half of them.
      const double eta =
          unit(rng) < 0.5 ? uniform(-0.3, 0.3) : uniform(-0.5 * std::numbers::pi, 0.5 * std::numbers::pi);
      const double omega = uniform(-std::numbers::pi, std::numbers::pi), e1 = c.flake.shape.e1, e2 = c.flake.shape.e2;
      auto signed_pow = [](double x, double e) { return std::copysign(std::pow(std::fabs(x), e), x); };
      const glm::dvec3 p(a * signed_pow(std::cos(eta), e1) * signed_pow(std::cos(omega), e2),
                         b * signed_pow(std::cos(eta), e1) * signed_pow(std::sin(omega), e2),
                         thickness * signed_pow(std::sin(eta), e1));
      const glm::dvec3 n = finite_difference_normal(c.flake, p);
      glm::dvec3 random_dir(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      direction = glm::normalize(random_dir - glm::dot(random_dir, n) * n);
      const double depth = std::exp(uniform(std::log(3e-5), std::log(3e-2)));
      target = p * (unit(rng) < 0.5 ? 1.0 - depth : 1.0 + depth);
    } else {
      if (c.family == 1) {
        // A point of the outline |u|^(2/e2) + |v|^(2/e2) = 1, moved in or out by up to 3%, at any height.
        const double theta = uniform(0.0, 2.0 * std::numbers::pi), e2 = c.flake.shape.e2, scale = uniform(0.97, 1.03);
        target = glm::dvec3(scale * a * std::copysign(std::pow(std::fabs(std::cos(theta)), e2), std::cos(theta)),
                            scale * b * std::copysign(std::pow(std::fabs(std::sin(theta)), e2), std::sin(theta)),
                            uniform(-1.0, 1.0) * thickness);
        const double z = uniform(-1.0, 1.0), r = std::sqrt(1.0 - z * z);
        direction = {r * std::cos(phi), r * std::sin(phi), z};
      } else {
        // Just above or below a face, nearly parallel to it.
        target = glm::dvec3(uniform(-1.0, 1.0) * a, uniform(-1.0, 1.0) * b,
                            (unit(rng) < 0.5 ? -1.0 : 1.0) * uniform(0.9, 1.02) * thickness);
        const double z = uniform(-0.03, 0.03), r = std::sqrt(1.0 - z * z);
        direction = {r * std::cos(phi), r * std::sin(phi), z};
      }
    }
    direction *= uniform(0.5, 2.0);
    c.ray = make_ray(glm::vec3(target - 3.0 * a / glm::length(direction) * direction), glm::vec3(direction));
    cases.push_back(c);
  }
  return cases;
}

bool finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

TEST(Superellipsoid, EllipsoidMatchesTheQuadratic) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  Superellipsoid flake;
  flake.half_axes = {1e-4f, 6e-5f, 3e-6f};
  flake.shape = {1.0f, 1.0f};
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    // Half the rays start inside the ellipsoid (their hit is the exit), half 2a away.
    const glm::vec3 target = 0.9f * glm::vec3(unit(rng), unit(rng), unit(rng)) * flake.half_axes;
    const glm::vec3 direction(unit(rng), unit(rng), unit(rng));
    const glm::vec3 origin = i % 2 ? target - 2e-4f * glm::normalize(direction) : target;
    const Ray ray = make_ray(origin, direction);
    const glm::dvec3 o = glm::dvec3(origin) / glm::dvec3(flake.half_axes),
                     d = glm::dvec3(direction) / glm::dvec3(flake.half_axes);
    const double qa = glm::dot(d, d), qb = glm::dot(o, d), qc = glm::dot(o, o) - 1.0;
    const double disc = qb * qb - qa * qc;
    FlakeHit hit;
    const bool found = intersect_superellipsoid(flake, ray, hit);
    if (disc < 0.0 || (-qb + std::sqrt(disc)) / qa < 0.0) {
      EXPECT_FALSE(found) << i;
      continue;
    }
    const double t_near = (-qb - std::sqrt(disc)) / qa, t_far = (-qb + std::sqrt(disc)) / qa;
    const double t = t_near >= 0.0 ? t_near : t_far;
    if (std::fabs(disc) < 1e-6 * qb * qb) continue;  // tangent within float rounding: either answer is right
    ASSERT_TRUE(found) << i;
    ++hits;
    // To a millionth of the half axes (for rays from 2a away, a few float ulps of t).
    const double scale = glm::length(d);
    EXPECT_NEAR(hit.t, t, 1e-6 / scale + 4.0 * std::numeric_limits<float>::epsilon() * t) << i;
    const glm::dvec3 p = glm::dvec3(origin) + t * glm::dvec3(direction);
    const glm::dvec3 expected = glm::normalize(p / glm::dvec3(flake.half_axes * flake.half_axes));
    EXPECT_GT(glm::dot(glm::dvec3(hit.normal), expected), 1.0 - 1e-6) << i;
  }
  EXPECT_GT(hits, 1000);
}

TEST(Superellipsoid, RayFromInsideHitsTheExitAndAShortRayMisses) {
  Superellipsoid flake;
  flake.half_axes = {1e-4f, 1e-4f, 2e-6f};
  flake.shape = {0.1f, 0.3f};
  FlakeHit hit;
  ASSERT_TRUE(intersect_superellipsoid(flake, make_ray({0, 0, 0}, {0, 0, 1}), hit));
  EXPECT_NEAR(hit.t, 2e-6f, 1e-11f);
  EXPECT_EQ(hit.normal, glm::vec3(0, 0, 1));
  ASSERT_TRUE(intersect_superellipsoid(flake, make_ray({0, 0, 1e-5f}, {0, 0, -1}), hit));
  EXPECT_NEAR(hit.t, 8e-6f, 1e-11f);
  EXPECT_EQ(hit.normal, glm::vec3(0, 0, 1));
  EXPECT_FALSE(intersect_superellipsoid(flake, make_ray({0, 0, 1e-5f}, {0, 0, -1}, 0.0f, 7.9e-6f), hit));
  EXPECT_FALSE(intersect_superellipsoid(flake, make_ray({0, 0, 0}, {1, 0, 0}, 0.0f, 0.9e-4f), hit));
  EXPECT_FALSE(intersect_superellipsoid(flake, make_ray({0, 0, 1e-5f}, {0, 0, 1}), hit));  // behind
}

// A ray from half a metre away (a camera's, turned into the flake frame) still meets the flake where it
// should: the bracket is found in double, so only t's own float rounding is left.
TEST(Superellipsoid, DistantOriginKeepsItsPrecision) {
  Superellipsoid flake;
  flake.half_axes = {1e-4f, 1e-4f, 2e-6f};
  flake.shape = {0.1f, 0.5f};
  const glm::dvec3 direction = glm::normalize(glm::dvec3(0.3, -0.2, -1.0));
  const glm::dvec3 target(2e-5, 1e-5, 0.0);  // the mid-plane; the ray meets the top face c/cos θ before it
  const Ray ray = make_ray(glm::vec3(target - 0.5 * direction), glm::vec3(direction));
  FlakeHit hit;
  ASSERT_TRUE(intersect_superellipsoid(flake, ray, hit));
  const glm::dvec3 o(ray.origin), d(ray.direction);
  const double expected = (2e-6 - o.z) / d.z;  // the flat top face, z = c
  EXPECT_NEAR(hit.t, expected, 2.0 * std::numeric_limits<float>::epsilon() * expected);
  EXPECT_NEAR(reference_gauge(flake, o + static_cast<double>(hit.t) * d), 1.0, 0.05);  // t's ulp is 3% of c
}

struct Comparison {
  int clear_hits = 0, clear_misses = 0, ambiguous = 0;
  int wrong = 0;                    // hit or miss unlike the reference
  int inaccurate = 0;               // t off by more than the tolerance and float rounding allow
  double worst_t_error = 0.0;       // the hit point's largest error along the ray, in half axes
  double worst_gauge_error = 0.0;   // the same as a change of N, |Δt|·|dN/dt|
  double worst_normal_error = 0.0;  // 1 − cos of the angle to the finite-difference normal
  int naive_missed[3] = {0, 0, 0};  // Newton on F in float with 10, 20, 40 steps
  int naive_double_missed = 0;      // Newton on F in double with 20 steps
  int march_missed = 0;             // marching in 64 steps
};

Comparison compare_with_reference(const std::vector<Case>& cases) {
  Comparison result;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const ReferenceHit ref = reference_intersect(c.flake, c.ray);
    FlakeHit hit;
    const bool found = intersect_superellipsoid(c.flake, c.ray, hit);
    // A ray whose least N is within 1e-5 of 1 passes within 1e-5 of the flake's size of its surface:
    // tangent, either answer right.
    if (std::fabs(ref.min_gauge - 1.0) < 1e-5) {
      ++result.ambiguous;
      continue;
    }
    if (found != ref.hit) {
      ++result.wrong;
      ADD_FAILURE() << "case " << i << " family " << c.family << " e " << c.flake.shape.e1 << " " << c.flake.shape.e2
                    << ": reference " << ref.hit << " exact " << found << " min N " << ref.min_gauge;
      continue;
    }
    if (!found) {
      ++result.clear_misses;
      continue;
    }
    ++result.clear_hits;
    // Positions in units of the flake's half axes: an error of 1e-6 is a millionth of its thickness.
    const glm::dvec3 scaled_direction = glm::dvec3(c.ray.direction) / glm::dvec3(c.flake.half_axes);
    const double scale =
        std::max({std::fabs(scaled_direction.x), std::fabs(scaled_direction.y), std::fabs(scaled_direction.z)});
    double naive_t;
    for (int b = 0; b < 3; ++b) {
      if (!naive_newton<float>(c.flake, c.ray, naive_t, 10 << b) || std::fabs(naive_t - ref.t) * scale > 1e-3) {
        ++result.naive_missed[b];
      }
    }
    if (!naive_newton<double>(c.flake, c.ray, naive_t, 20) || std::fabs(naive_t - ref.t) * scale > 1e-3) {
      ++result.naive_double_missed;
    }
    if (!naive_march(c.flake, c.ray, naive_t) || std::fabs(naive_t - ref.t) * scale > 1e-3) {
      ++result.march_missed;
    }
    result.worst_t_error = std::max(result.worst_t_error, std::fabs(hit.t - ref.t) * scale);
    // The error as a change of N along the ray (|Δt|·|dN/dt|): the test's accuracy normal to the surface,
    // which grazing rays keep even where t itself is ill-conditioned. Beyond the solver's tolerance it may
    // exceed it only by rounding t to float.
    const glm::dvec3 o(c.ray.origin), d(c.ray.direction);
    const double dt = 1e-9 * ref.t;
    const double slope =
        std::fabs(reference_gauge(c.flake, o + (ref.t + dt) * d) - reference_gauge(c.flake, o + (ref.t - dt) * d)) /
        (2.0 * dt);
    const double ulp = std::nextafter(static_cast<float>(ref.t), 1e30f) - static_cast<float>(ref.t);
    const double gauge_error = std::fabs(hit.t - ref.t) * slope;
    result.worst_gauge_error = std::max(result.worst_gauge_error, gauge_error);
    if (gauge_error > 3e-6 + slope * ulp) {
      ++result.inaccurate;
      ADD_FAILURE() << "case " << i << " family " << c.family << ": t " << hit.t << " reference " << ref.t;
    }
    const glm::dvec3 p = glm::dvec3(c.ray.origin) + ref.t * glm::dvec3(c.ray.direction);
    const glm::dvec3 expected = finite_difference_normal(c.flake, p);
    result.worst_normal_error = std::max(result.worst_normal_error, 1.0 - glm::dot(glm::dvec3(hit.normal), expected));
    EXPECT_TRUE(finite(hit.normal)) << i;
  }
  return result;
}

TEST(Superellipsoid, ThinSharpFlakesMatchTheBruteForceReference) {
  const std::vector<Case> cases = random_cases(4500, 20021);
  const Comparison r = compare_with_reference(cases);
  std::printf(
      "clear hits %d, clear misses %d, ambiguous %d, wrong %d, inaccurate %d; worst position error "
      "%.3g half axes, as N %.3g; worst 1 - cos(normal) %.3g; of the hits, Newton on F missed %d "
      "(10 steps), %d (20), %d (40), marching in 64 steps %d; Newton on F in double (20 steps) %d\n",
      r.clear_hits, r.clear_misses, r.ambiguous, r.wrong, r.inaccurate, r.worst_t_error, r.worst_gauge_error,
      r.worst_normal_error, r.naive_missed[0], r.naive_missed[1], r.naive_missed[2], r.march_missed,
      r.naive_double_missed);
  EXPECT_EQ(r.wrong, 0);
  EXPECT_GT(r.clear_hits, 1500);
  EXPECT_GT(r.clear_misses, 500);
  EXPECT_LT(r.ambiguous, 45);  // 1%: the families aim at the rim, not at tangency
  EXPECT_EQ(r.inaccurate, 0);
  EXPECT_LT(r.worst_normal_error, 1e-6);  // 1.4 mrad
  // The same rays defeat the classic solver in float (in double, with 20 steps, it finds them: F is convex
  // too, only badly conditioned). Without this, a wrong solver might pass the comparison above.
  EXPECT_GT(r.naive_missed[1], r.clear_hits / 10);
}

// Seen through a coat, rays meet a flake at most ~50° from its normal (refraction into urushi, n ≈ 1.5, keeps
// them within 42° of the surface normal, and flakes tilt a little). There the platelet and the exact flake
// agree on hit or miss wherever the ray crosses the mid-plane further than c·tan θ (the drift of the ray
// across the flake's thickness) from the rim, and the exact hit lies before the platelet's by at most the
// length of ray inside the slab |z| ≤ c, c/cos θ.
TEST(Superellipsoid, PlateletAgreesWithTheExactFlakeAwayFromTheRim) {
  std::mt19937 rng(1311);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  int both_hit = 0, both_missed = 0, near_rim = 0, near_rim_disagree = 0;
  double worst_excess = 0.0;  // of the t difference over c/cos θ
  for (int i = 0; i < 20000; ++i) {
    Superellipsoid flake;
    const double a = kWidth, b = kWidth * uniform(0.5, 1.0), c = a * std::exp(uniform(std::log(0.01), std::log(0.1)));
    flake.half_axes = glm::vec3(glm::dvec3(a, b, c));
    flake.shape.e1 = static_cast<float>(std::exp(uniform(std::log(0.05), 0.0)));
    flake.shape.e2 = static_cast<float>(std::exp(uniform(std::log(0.05), 0.0)));
    const double theta = std::acos(uniform(std::cos(glm::radians(50.0)), 1.0)),
                 phi = uniform(0.0, 2.0 * std::numbers::pi);
    glm::dvec3 direction(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                         (i % 2 ? 1.0 : -1.0) * std::cos(theta));
    const glm::dvec3 crossing(uniform(-1.2, 1.2) * a, uniform(-1.2, 1.2) * b, 0.0);
    direction *= uniform(0.5, 2.0);
    const Ray ray = make_ray(glm::vec3(crossing - 3.0 * a / glm::length(direction) * direction), glm::vec3(direction));
    const double e2 = flake.shape.e2;
    const double outline = std::pow(
        std::pow(std::fabs(crossing.x / a), 2.0 / e2) + std::pow(std::fabs(crossing.y / b), 2.0 / e2), 0.5 * e2);
    const double margin = 2.0 * c * std::tan(theta) / b + 1e-4;
    FlakeHit exact, platelet;
    const bool exact_found = intersect_superellipsoid(flake, ray, exact);
    const bool platelet_found = intersect_platelet(flake, ray, platelet);
    if (std::fabs(outline - 1.0) <= margin) {
      ++near_rim;
      near_rim_disagree += exact_found != platelet_found;
      continue;
    }
    ASSERT_EQ(exact_found, platelet_found) << i << " outline " << outline;
    if (!exact_found) {
      ++both_missed;
      continue;
    }
    ++both_hit;
    EXPECT_LT(glm::dot(glm::dvec3(platelet.normal), direction), 0.0) << i;  // faces the ray
    const double length = glm::length(direction), slab = c / std::cos(theta);
    const double difference = (static_cast<double>(platelet.t) - exact.t) * length;
    // Both t are floats at ~3a: a few of their ulps on top (flat faces are met exactly at z = ±c).
    const double rounding = 4.0 * std::numeric_limits<float>::epsilon() * platelet.t * length;
    EXPECT_GE(difference, -rounding) << i;  // the exact surface is met first
    EXPECT_LE(difference, slab + rounding) << i;
    worst_excess = std::max(worst_excess, difference / slab);
  }
  std::printf(
      "both hit %d, both missed %d; near the rim %d, of which the platelet decided differently %d; "
      "largest t difference %.4f c/cos θ\n",
      both_hit, both_missed, near_rim, near_rim_disagree, worst_excess);
  EXPECT_GT(both_hit, 5000);
  EXPECT_GT(both_missed, 2000);
}

// The platelet's inside test against the outline itself, just inside and just outside it (1 ± 1e-4), for
// outlines on both sides of the ellipse (the shortcuts by the diamond, the circle and the square differ).
TEST(Superellipsoid, PlateletFollowsTheOutline) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  for (float e2 : {0.05f, 0.3f, 0.999f, 1.0f, 1.001f, 1.5f, 2.0f}) {
    Superellipsoid flake;
    flake.half_axes = {1e-4f, 6e-5f, 2e-6f};
    flake.shape = {0.2f, e2};
    for (int i = 0; i < 2000; ++i) {
      const double theta = angle(rng), scale = i % 2 ? 1.0 - 1e-4 : 1.0 + 1e-4;
      const auto signed_pow = [](double x, double e) { return std::copysign(std::pow(std::fabs(x), e), x); };
      const glm::dvec3 crossing(scale * 1e-4 * signed_pow(std::cos(theta), e2),
                                scale * 6e-5 * signed_pow(std::sin(theta), e2), 0.0);
      const glm::dvec3 direction(0.3, -0.2, -1.0);
      FlakeHit hit;
      const Ray ray = make_ray(glm::vec3(crossing - 3e-6 * direction), glm::vec3(direction));
      EXPECT_EQ(intersect_platelet(flake, ray, hit), i % 2 == 1) << e2 << " " << theta;
    }
  }
}

// Rays along and through the axes' planes, the box's edges and corners, for exponents down to 0.05 and up to
// 2 (where a p-norm's exponent p − 1 is 0): never NaN or infinity, hits within the interval with unit
// normals on the surface, and the known answers on the axes.
TEST(Superellipsoid, SpecialRaysGiveFiniteAnswers) {
  const float a = 1e-4f, b = 7e-5f, c = 2e-6f;
  const glm::vec3 corner(a, b, c);
  std::vector<Ray> rays;
  for (float sz : {-1.0f, 1.0f}) {
    rays.push_back(make_ray({0, 0, 3 * sz * c}, {0, 0, -sz}));                // down the z axis
    rays.push_back(make_ray({3 * sz * a, 0, 0}, {-sz, 0, 0}));                // along the x axis
    rays.push_back(make_ray({0, 3 * sz * b, 0}, {0, -sz, 0}));                // along the y axis
    rays.push_back(make_ray(2.0f * sz * corner, -sz * corner));               // through the centre from a corner
    rays.push_back(make_ray(sz * corner + glm::vec3(0, 0, c), {0, 0, -sz}));  // down a vertical edge
    rays.push_back(make_ray({-2 * a, sz * b, sz * c}, {1, 0, 0}));            // along a box edge
    rays.push_back(make_ray({-2 * a, 0, sz * c}, {1, 0, 0}));                 // along a face, tangent at its centre
    rays.push_back(make_ray({0, -2 * b, sz * c}, {0, 1, 0}));
    rays.push_back(make_ray({sz * a, sz * b, 2 * c}, {0, 0, -1}));  // at the box's vertical corner
    rays.push_back(make_ray({0, 0, 0}, {sz, 0, 0}));                // from the centre
    rays.push_back(make_ray({0, 0, 0}, {0, 0, sz}));
    rays.push_back(make_ray({0, 0, 0}, {sz * a, b, c}));
    rays.push_back(make_ray({0.5f * a, 0, 3 * c}, {0, 0, -sz}));      // in the plane y = 0
    rays.push_back(make_ray({0, 0.5f * b, 3 * c}, {sz * a, 0, -c}));  // in the plane x = 0, oblique
    rays.push_back(make_ray({0, 0, 3 * c}, {0, 0, 0}));               // no direction
  }
  const Superellipsoid flakes[] = {{{a, b, c}, {0.05f, 0.05f}}, {{a, b, c}, {0.05f, 1.0f}}, {{a, b, c}, {1.0f, 0.05f}},
                                   {{a, b, c}, {0.3f, 0.6f}},   {{a, b, c}, {1.0f, 1.0f}},  {{a, b, c}, {2.0f, 2.0f}}};
  for (const Superellipsoid& flake : flakes) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const Ray& ray = rays[i];
      FlakeHit hit;
      if (intersect_superellipsoid(flake, ray, hit)) {
        EXPECT_TRUE(std::isfinite(hit.t) && hit.t >= ray.t_min && hit.t <= ray.t_max) << i;
        EXPECT_TRUE(finite(hit.normal)) << i;
        EXPECT_NEAR(glm::length(hit.normal), 1.0f, 1e-5f) << i;
        const glm::dvec3 p = glm::dvec3(ray.origin) + static_cast<double>(hit.t) * glm::dvec3(ray.direction);
        EXPECT_NEAR(reference_gauge(flake, p), 1.0, 1e-5) << i;
      }
      if (intersect_platelet(flake, ray, hit)) {
        EXPECT_TRUE(std::isfinite(hit.t) && finite(hit.normal)) << i;
      }
    }
    FlakeHit hit;
    ASSERT_TRUE(intersect_superellipsoid(flake, rays[0], hit));  // from z = −3c upwards
    EXPECT_NEAR(hit.t, 2 * c, 1e-6 * c);
    EXPECT_EQ(hit.normal, glm::vec3(0, 0, -1));
    ASSERT_TRUE(intersect_superellipsoid(flake, rays[1], hit));  // from x = −3a along +x
    EXPECT_NEAR(hit.t, 2 * a, 1e-6 * a);
    EXPECT_EQ(hit.normal, glm::vec3(-1, 0, 0));
    ASSERT_TRUE(intersect_platelet(flake, rays[0], hit));
    EXPECT_NEAR(hit.t, 3 * c, 1e-6 * c);
    EXPECT_EQ(hit.normal, glm::vec3(0, 0, -1));
    EXPECT_FALSE(intersect_superellipsoid(flake, rays[5], hit));  // a box edge is outside every flake
    EXPECT_FALSE(intersect_platelet(flake, rays[1], hit));        // in the platelet's plane
  }
}

}  // namespace
}  // namespace urushi
