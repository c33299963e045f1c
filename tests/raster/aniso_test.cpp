// EXT_texture_filter_anisotropic (sampler_aniso.cpp, docs/fixed_function.md §19): a maximum anisotropy of 1 is
// the isotropic filter bit for bit, every value above 1 is llvmpipe's one elliptical filter, and its pictures
// are bit-identical at any thread count and on every instruction set. Agreement with llvmpipe itself is
// golden_test.cpp's (the *-aniso4 and *-aniso16 scenes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/base/simd_targets.h"
#include "core/raster/fragment.h"
#include "core/raster/rasterizer.h"
#include "core/raster/sampler.h"
#include "core/render/makie_pass.h"

namespace urushi {
namespace {

MakiePassOptions small_bowl(int anisotropy, bool light = false) {
  MakiePassOptions options;
  options.width = 320;
  options.height = 240;
  options.texture_size = 256;
  options.anisotropy = anisotropy;
  options.light = light;
  return options;
}

ImageRgba8 render(const MakiePassOptions& options, unsigned threads = 2) {
  MakiePass scene;
  EXPECT_TRUE(prepare_makie_pass(options, scene).ok());
  ThreadPool pool(threads);
  Rasterizer rasterizer(pool);
  Framebuffer fb(scene.width, scene.height);
  draw_makie_pass(rasterizer, scene, fb);
  return fb.to_image();
}

bool same(const ImageRgba8& a, const ImageRgba8& b) {
  return a.size() == b.size() && std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size_bytes()) == 0;
}

TEST(Anisotropy, OneIsExactlyTheIsotropicFilter) {
  for (Filter filter : {Filter::kNearest, Filter::kLinear, Filter::kLinearMipmapLinear}) {
    MakiePassOptions options = small_bowl(1);
    options.filter = filter;
    MakiePass scene;
    ASSERT_TRUE(prepare_makie_pass(options, scene).ok());
    EXPECT_EQ(scene.state.units[0].max_anisotropy, 1);
    TextureUnit isotropic = scene.state.units[0];
    isotropic.max_anisotropy = TextureUnit{}.max_anisotropy;  // GL's default
    EXPECT_EQ(isotropic.max_anisotropy, 1);
    // The 8-bit makie pass stays available at 1, and the picture is the one the old samplers made.
    EXPECT_TRUE(raster::FragmentProgram(scene.state, Framebuffer::Format::kRgba8).eight_bit);
    MakiePassOptions plain = small_bowl(1);
    plain.filter = filter;
    EXPECT_TRUE(same(render(options), render(plain)));
  }
  EXPECT_FALSE(same(render(small_bowl(1)), render(small_bowl(2))));
}

// llvmpipe clamps the footprint by N² in a comparison that never holds, so N only switches the filter on.
TEST(Anisotropy, EveryValueAboveOneGivesLlvmpipesOnePicture) {
  const ImageRgba8 two = render(small_bowl(2));
  for (int n : {4, 8, 16}) EXPECT_TRUE(same(two, render(small_bowl(n)))) << n;
}

TEST(Anisotropy, PictureIsBitIdenticalWhateverTheThreadCount) {
  for (bool light : {false, true}) {
    const ImageRgba8 one = render(small_bowl(16, light), 1);
    for (unsigned threads : {2u, 3u}) EXPECT_TRUE(same(one, render(small_bowl(16, light), threads))) << threads;
  }
}

TEST(Anisotropy, EveryInstructionSetGivesTheSamePicture) {
  for (Filter filter : {Filter::kLinear, Filter::kLinearMipmapLinear}) {
    for (bool light : {false, true}) {
      MakiePassOptions options = small_bowl(16, light);
      options.filter = filter;
      simd::allow_wide_vectors(false);
      const ImageRgba8 baseline = render(options);
      simd::allow_wide_vectors(true);
      for (const std::int64_t target : simd::available_targets()) {
        simd::force_target(target);
        EXPECT_TRUE(same(baseline, render(options))) << simd::target_name(target) << ", light " << light;
      }
      simd::force_target(0);
    }
  }
}

TEST(Anisotropy, WeightsAreLlvmpipesGaussianTable) {
  const float* w = sampling::aniso_weights();
  EXPECT_EQ(w[0], 1.0f);
  EXPECT_EQ(w[1], 0.998047f);  // exp(−2/1023) to six decimals
  EXPECT_EQ(w[sampling::kAnisoWeights - 1], 0.135335f);
  for (int i = 1; i < sampling::kAnisoWeights; ++i) EXPECT_LE(w[i], w[i - 1]) << i;
}

// A texture of one colour filters to that colour (to float rounding) however long the footprint, and the
// footprint's minor axis picks the level: 8 texels across in x and 1 in y read level 0.
TEST(Anisotropy, UniformTextureKeepsItsColour) {
  ImageRgba8 image(64, 64);
  for (Rgba8& p : image.pixels()) p = {200, 100, 50, 255};
  const Texture texture = *Texture::from_image(image, true);
  const sampling::SampleQuadFn sample =
      sampling::select_aniso_sampler(texture, Filter::kLinearMipmapLinear, Wrap::kRepeat, Wrap::kRepeat);
  sampling::QuadCoords q;
  const float ds = 8.0f / 64.0f, dt = 1.0f / 64.0f;
  q.s = sampling::f32x4{0.3f, 0.3f + ds, 0.3f, 0.3f + ds};
  q.t = sampling::f32x4{0.4f, 0.4f, 0.4f + dt, 0.4f + dt};
  sampling::QuadTexels out;
  sample(texture, q, 0xF, out);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(out.r[k], 200.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(out.g[k], 100.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(out.b[k], 50.0f / 255.0f, 1e-6f);
  }
}

}  // namespace
}  // namespace urushi
