// urushi against llvmpipe without Mesa: every conformance scene (tools/llvmpipe/scenes.h) is rendered through
// urushi and compared with llvmpipe's picture of it, stored in fixtures/raster/llvmpipe/ by
// `tools/llvmpipe/conformance.sh --update-goldens fixtures/raster/llvmpipe`.
//
// Tolerances are the conformance goals, counted over the pixels that either picture covers (the
// background would otherwise inflate them): nearest, bilinear and flat scenes need ≥ 99.5 % of pixels within
// 1/255 of llvmpipe, trilinear ones ≥ 99 % within 2/255 — also the anisotropic scenes' (*-aniso4, *-aniso16), whose
// trilinear goal is issue 21's for 16× anisotropic filtering. Scenes of several draws (the stencil scenes:
// stencil-mask, planar-mirror and their -4x forms) are drawn in order into one framebuffer, as llvmpipe drew
// them, and held to the same goals. A failing scene leaves urushi's picture and a diff
// (red: over the tolerance) in the build tree's test-output/raster-golden/. Every scene is also drawn with the
// kernels dispatched to each instruction set this processor supports, which must give the same bits: at its
// trilinear filter (or flat), the one that runs the most kernels; its nearest and bilinear cases on every target
// are Determinism.WideVectorsGiveTheSamePicture's (rasterizer_test.cpp). Under qemu's SVE each target's draw
// costs seconds, and the ARM64 CI run has a budget.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "core/base/simd_targets.h"
#include "core/image/compare.h"
#include "core/image/png.h"
#include "core/raster/rasterizer.h"
#include "tools/llvmpipe/scenes.h"

namespace urushi {
namespace {

using conformance::ConformanceScene;
using conformance::SceneSetup;

struct GoldenCase {
  std::string scene;
  Filter filter;
  std::string label;  // "nearest", "bilinear", "trilinear" or "flat"
};

std::vector<GoldenCase> golden_cases() {
  std::vector<GoldenCase> cases;
  for (const ConformanceScene& scene : conformance::conformance_scenes()) {
    SceneSetup setup;
    if (!scene.build(setup).ok()) continue;  // reported by the test itself below
    if (!setup.textured()) {
      cases.push_back({scene.name, Filter::kNearest, "flat"});
      continue;
    }
    for (Filter filter : conformance::kFilters) cases.push_back({scene.name, filter, conformance::filter_name(filter)});
  }
  return cases;
}

void PrintTo(const GoldenCase& c, std::ostream* os) {
  *os << c.scene << "-" << c.label;
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

ImageRgba8 render(const SceneSetup& setup) {
  ThreadPool pool(2);
  Rasterizer rasterizer(pool);
  Framebuffer fb(setup.width, setup.height, Framebuffer::Format::kRgba8, setup.samples);
  rasterizer.clear(fb, setup.clear, 1.0f);
  for (const conformance::SceneDraw& draw : setup.draws()) rasterizer.draw(draw.arrays, draw.state, fb);
  return opaque(fb.to_image());  // goldens are stored opaque
}

TEST_P(Golden, MatchesLlvmpipe) {
  const GoldenCase& c = GetParam();
  const auto scenes = conformance::conformance_scenes();
  const auto scene = std::find_if(scenes.begin(), scenes.end(), [&](const auto& s) { return s.name == c.scene; });
  ASSERT_NE(scene, scenes.end());
  SceneSetup setup;
  ASSERT_TRUE(scene->build(setup).ok());
  if (setup.textured()) setup.set_filter(c.filter);
  const ImageRgba8 picture = render(setup);
  const bool every_target = c.filter == Filter::kLinearMipmapLinear || c.label == "flat";
  for (const std::int64_t target : every_target ? simd::available_targets() : std::vector<std::int64_t>{}) {
    simd::force_target(target);
    const ImageRgba8 on_target = render(setup);
    simd::force_target(0);
    ASSERT_EQ(on_target.size(), picture.size());
    EXPECT_EQ(std::memcmp(on_target.pixels().data(), picture.pixels().data(), picture.pixels().size_bytes()), 0)
        << simd::target_name(target) << " differs from " << simd::target_name(simd::dispatched_target());
  }

  const std::string name = c.scene + "-" + c.label;
  auto golden = read_png(std::filesystem::path(URUSHI_FIXTURES) / "raster" / "llvmpipe" / (name + ".png"));
  ASSERT_TRUE(golden.ok()) << golden.error().message;
  ASSERT_EQ(golden->width(), picture.width());
  ASSERT_EQ(golden->height(), picture.height());

  const int tolerance = c.filter == Filter::kLinearMipmapLinear ? 2 : 1;
  const double goal = c.filter == Filter::kLinearMipmapLinear ? 0.99 : 0.995;
  const Rgba8 clear{static_cast<std::uint8_t>(std::lrint(setup.clear.r * 255)),
                    static_cast<std::uint8_t>(std::lrint(setup.clear.g * 255)),
                    static_cast<std::uint8_t>(std::lrint(setup.clear.b * 255)), 255};
  long covered = 0, within = 0;
  for (std::size_t i = 0; i < picture.size(); ++i) {
    const Rgba8 a = picture.pixels()[i], b = golden->pixels()[i];
    if (a == clear && b == clear) continue;
    ++covered;
    int d = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
    within += d <= tolerance;
  }
  ASSERT_GT(covered, picture.size() / 50) << "the scene draws almost nothing";
  const double fraction = static_cast<double>(within) / static_cast<double>(covered);
  RecordProperty("fraction_within", std::to_string(fraction));
  if (fraction < goal) {
    const auto dir = std::filesystem::path(URUSHI_TEST_OUTPUT) / "raster-golden";
    std::filesystem::create_directories(dir);
    (void)write_png(dir / (name + "-urushi.png"), picture);
    (void)write_png(dir / (name + "-diff.png"), diff_image(picture, *golden, tolerance));
  }
  EXPECT_GE(fraction, goal) << name << ": " << within << " of " << covered << " covered pixels within " << tolerance
                            << "/255 of llvmpipe";
}

std::string case_name(const ::testing::TestParamInfo<GoldenCase>& param) {
  std::string n = param.param.scene + "_" + param.param.label;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

INSTANTIATE_TEST_SUITE_P(Llvmpipe, Golden, ::testing::ValuesIn(golden_cases()), case_name);

}  // namespace
}  // namespace urushi
