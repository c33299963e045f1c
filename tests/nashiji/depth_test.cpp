// Issue 8's depth measurement (tools/nashiji/depth_rig.h says how): flakes at known depths under a 1 mm clear
// coat, a stereo pair looking straight down from 0.25 m with the eyes 64 mm apart, each sparkle's centroid
// triangulated back into the room. The nashiji tracer's claim is that each eye sees a flake where refraction
// puts it, so the triangulated depth must be the flake's apparent depth — not the surface, where a glint
// texture would draw it.
#include <gtest/gtest.h>

#include <cmath>

#include "tools/nashiji/depth_rig.h"

namespace urushi {
namespace {

// The tolerance. A centroid of a sparkle ~6 pixels wide at 16 spp is good to a few hundredths of a pixel; at
// this rig a disparity of one pixel is Z²/(f·B) = 0.25² / (8000 · 0.064) ≈ 0.12 mm of depth, so 0.05 px is
// 6 µm. The flake's finite size adds a bias: its rim is refracted a little differently from its centre. 15 µm
// + 2 % of the expected depth covers both with room (the worst error seen is 9 µm, nashiji_measure's table),
// and is under a third of the smallest step between the depths measured (0.01 → 0.1 mm: 60 µm of apparent
// depth), so neighbouring depths cannot be confused.
constexpr double kToleranceM = 15e-6;
constexpr double kToleranceRelative = 0.02;

TEST(NashijiDepth, StereoSparklesTriangulateToTheApparentDepthUnderTheSurface) {
  ThreadPool pool(2);
  const depth_rig::Rig rig;
  const std::vector<double> depths = {0.01e-3, 0.1e-3, 0.3e-3, 0.6e-3, 0.9e-3};
  const auto results = depth_rig::measure(rig, depths, pool);
  ASSERT_EQ(results.size(), depths.size());
  for (const depth_rig::Result& r : results) {
    SCOPED_TRACE("flake at d = " + std::to_string(r.depth_m * 1e3) + " mm");
    ASSERT_TRUE(r.found) << "the flake's sparkle was not seen by both eyes";
    // The exact apparent depth is the paraxial d/n within the 0.5 % the 7° of the eyes make.
    EXPECT_NEAR(r.exact_m, r.paraxial_m, 0.01 * r.paraxial_m + 1e-9);
    EXPECT_NEAR(r.measured_m, r.exact_m, kToleranceM + kToleranceRelative * r.exact_m)
        << "measured " << r.measured_m * 1e3 << " mm, expected " << r.exact_m * 1e3 << " mm";
  }
  // The shallowest flake (0.01 mm, apparent 0.007 mm) is the surface mark: the triangulation puts it on the
  // surface, within the tolerance.
  EXPECT_LT(std::abs(results.front().measured_m), kToleranceM + results.front().exact_m);
  // Glints carry their depth: each deeper flake is seen deeper than the one above it by at least half the
  // expected step, and from 0.3 mm on, ten tolerances (0.15 mm) below the surface, where a surface glint
  // model would put all of them (measured depth 0, disparity 0).
  for (std::size_t k = 1; k < results.size(); ++k) {
    EXPECT_GT(results[k].measured_m - results[k - 1].measured_m, 0.5 * (results[k].exact_m - results[k - 1].exact_m));
    EXPECT_GT(results[k].disparity_px, results[k - 1].disparity_px);
    if (results[k].depth_m >= 0.3e-3) {
      EXPECT_GT(results[k].measured_m, 10.0 * kToleranceM);
    }
  }
}

// Without refraction (n = 1) the same flakes must triangulate to their true depths: the measurement itself
// adds nothing that looks like refraction.
TEST(NashijiDepth, WithoutRefractionTheDepthIsTheTrueOne) {
  ThreadPool pool(2);
  depth_rig::Rig rig;
  rig.ior = 1.0;
  const std::vector<double> depths = {0.3e-3, 0.9e-3};
  const auto results = depth_rig::measure(rig, depths, pool);
  ASSERT_EQ(results.size(), depths.size());
  for (const depth_rig::Result& r : results) {
    ASSERT_TRUE(r.found);
    EXPECT_NEAR(r.exact_m, r.depth_m, 1e-9);
    EXPECT_NEAR(r.measured_m, r.depth_m, kToleranceM + kToleranceRelative * r.depth_m);
  }
}

}  // namespace
}  // namespace urushi
