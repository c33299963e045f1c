// EXT_texture_filter_anisotropic (sampler_aniso.cpp, docs/fixed_function.md §19): a maximum anisotropy of 1 is
// the isotropic filter bit for bit, every value above 1 is llvmpipe's one elliptical filter, and its pictures
// are bit-identical at any thread count and on every instruction set. Agreement with llvmpipe itself is
// golden_test.cpp's (the *-aniso4 and *-aniso16 scenes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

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

// Every output bit of the elliptical filter, pinned: a hash of its results over quads of every kind (footprints
// from a fraction of a texel to many, any orientation, partial masks; power-of-two and other sizes, repeat and
// clamp, 8-bit and float texels, with and without mip levels), on every compiled target. The value is that of
// the filter which golden_test.cpp measured against llvmpipe: a faster walk of the ellipse must keep it. The
// quads come from integer hashes and + − × ÷ only, so the same inputs on every machine.
std::uint64_t aniso_outputs_hash() {
  std::uint32_t state = 0x2545F491u;
  auto next = [&state] {  // xorshift32
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
  };
  auto unit = [&next] { return static_cast<float>(next() >> 8) * (1.0f / 16777216.0f); };  // [0, 1)
  std::vector<Texture> textures;
  for (const auto& [w, h] : {std::pair{64, 64}, std::pair{48, 40}}) {
    ImageRgba8 image(w, h);
    for (Rgba8& p : image.pixels()) {
      const std::uint32_t v = next();
      p = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v >> 16),
           static_cast<std::uint8_t>(v >> 24)};
    }
    textures.push_back(*Texture::from_image(image, true));
  }
  ImageRgbaF image(30, 50);
  for (RgbaF& p : image.pixels()) p = {unit() * 4.0f - 1.0f, unit(), unit() * 100.0f, unit()};
  textures.push_back(*Texture::from_image(image, true));
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a over the results' bits
  for (const Texture& texture : textures) {
    for (const Filter filter : {Filter::kLinearMipmapLinear, Filter::kLinear}) {
      for (int wrap = 0; wrap < 4; ++wrap) {
        const sampling::SampleQuadFn sample =
            sampling::select_aniso_sampler(texture, filter, wrap & 1 ? Wrap::kClampToEdge : Wrap::kRepeat,
                                           wrap & 2 ? Wrap::kClampToEdge : Wrap::kRepeat);
        for (int n = 0; n < 600; ++n) {
          // The major axis 1/4 to 1/256 of the texture (1/32 to 1/256 unmipmapped, whose box is in level 0's
          // texels), the minor 1 to 1/16 of it, at any angle.
          const int shrink = filter == Filter::kLinear ? 32 << (next() % 4) : 4 << (next() % 7);
          const float ax = (unit() * 2.0f - 1.0f) / static_cast<float>(shrink);
          const float ay = (unit() * 2.0f - 1.0f) / static_cast<float>(shrink);
          const float ratio = 1.0f + unit() * 15.0f;
          const float bx = -ay / ratio + ax * (unit() * 0.2f - 0.1f), by = ax / ratio + ay * (unit() * 0.2f - 0.1f);
          const float s0 = unit() * 5.0f - 2.0f, t0 = unit() * 5.0f - 2.0f;
          sampling::QuadCoords q;
          q.s = sampling::f32x4{s0 + bx, s0 + ax + bx, s0, s0 + ax};
          q.t = sampling::f32x4{t0 + by, t0 + ay + by, t0, t0 + ay};
          const unsigned mask = next() % 2 ? 0xFu : 1u + next() % 15u;
          sampling::QuadTexels out{};
          sample(texture, q, mask, out);
          for (int k = 0; k < 4; ++k) {
            if (!(mask & (1u << k))) continue;
            for (const float c : {out.r[k], out.g[k], out.b[k], out.a[k]}) {
              std::uint32_t bits;
              std::memcpy(&bits, &c, sizeof bits);
              for (int b = 0; b < 4; ++b) hash = (hash ^ ((bits >> (8 * b)) & 255u)) * 1099511628211ull;
            }
          }
        }
      }
    }
  }
  return hash;
}

TEST(Anisotropy, EveryOutputBitIsPinnedOnEveryTarget) {
  constexpr std::uint64_t kPinned = 2387792976503968156ull;
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    EXPECT_EQ(aniso_outputs_hash(), kPinned) << simd::target_name(target);
  }
  simd::force_target(0);
}

}  // namespace
}  // namespace urushi
