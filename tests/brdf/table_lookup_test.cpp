// The tables' lookups, bit for bit: hashes of every value that a sweep of direction pairs reads from the
// specular-frame table, its two foils and the tables that tabulate() and GridSearch choose, in every
// interpolation and value space. The hashes were taken before the table's four concepts (grid, search, table,
// file) moved into files of their own; a refactor that keeps the lookup keeps them. They hold for x86-64
// (SSE2, glibc's libm, no contraction of a·b + c), and the specular-frame table's for ARM64 too. The foils'
// do not hold there: they call glibc's atan2f and acosf, which give another last bit on ARM64 for about 0.1 %
// and 0.6 % of inputs (sinf, cosf, expf, logf and powf agree on both).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <string>

#include "core/base/hash.h"
#include "core/brdf/comparison_tables.h"
#include "core/brdf/presets.h"
#include "core/brdf/specular_frame_table.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

const TableOptions kAllOptions[] = {
    {Interpolation::kCubic, ValueSpace::kLog},
    {Interpolation::kCubic, ValueSpace::kLinear},
    {Interpolation::kMultilinear, ValueSpace::kLog},
    {Interpolation::kMultilinear, ValueSpace::kLinear},
};

BrdfPtr preset(const std::string& name) {
  auto p = make_preset(name);
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message);
  return *p;
}

std::uint64_t add(std::uint64_t h, float v) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return mix64(h ^ bits);
}

std::uint64_t add(std::uint64_t h, const Rgb& f) {
  return add(add(add(h, f.r), f.g), f.b);
}

// Every value `brdf` gives on a fixed sweep of pairs, some below the horizon, some grazing, some at the pole.
std::uint64_t sweep(const Brdf& brdf, std::uint64_t h = 1) {
  for (int i = 0; i <= 12; ++i) {
    const float theta_i = 1.58f * static_cast<float>(i) / 12.0f;
    const glm::vec3 wi(std::sin(theta_i), 0.0f, std::cos(theta_i));
    h = add(h, brdf.eval(wi, mirror(wi)));
    for (int j = 0; j <= 16; ++j) {
      const float theta_o = 1.6f * static_cast<float>(j) / 16.0f;
      for (int k = 0; k <= 9; ++k) {
        const float phi_o = 2.0f * kPi * static_cast<float>(k) / 9.0f + 0.1f;
        const glm::vec3 wo(std::sin(theta_o) * std::cos(phi_o), std::sin(theta_o) * std::sin(phi_o), std::cos(theta_o));
        h = add(h, brdf.eval(wi, wo));
      }
    }
  }
  return h;
}

#if defined(__x86_64__)
#define URUSHI_SKIP_OFF_X86_64()
#else
#define URUSHI_SKIP_OFF_X86_64() GTEST_SKIP() << "hashes taken on x86-64"
#endif
#if defined(__x86_64__) || defined(__aarch64__)
#define URUSHI_SKIP_OFF_X86_64_AND_ARM64()
#else
#define URUSHI_SKIP_OFF_X86_64_AND_ARM64() GTEST_SKIP() << "hashes taken on x86-64 and ARM64"
#endif

TEST(TableLookup, SpecularFrameTableBitForBit) {
  URUSHI_SKIP_OFF_X86_64_AND_ARM64();
  const BrdfPtr source = preset("gold-metallic-paint2");
  std::uint64_t h = 1;
  for (const TableOptions& options : kAllOptions) {
    for (bool centred : {true, false}) {
      h = sweep(SpecularFrameTable::build(*source, {6, 14, 5, kPi, 2.5f, centred, options}), h);
      h = sweep(SpecularFrameTable::build(*source, {5, 9, 3, 0.5f * kPi, 1.0f, centred, options}), h);
      h = sweep(SpecularFrameTable::build(*source, {1, 7, 1, 1.2f, 3.0f, centred, options}), h);
      h = sweep(SpecularFrameTable::build(*source, {2, 2, 2, kPi, 1.5f, centred, options}), h);
    }
  }
  EXPECT_EQ(h, 82151181701782142u);
}

TEST(TableLookup, FoilsBitForBit) {
  URUSHI_SKIP_OFF_X86_64();
  const BrdfPtr source = preset("gold-metallic-paint");
  std::uint64_t h = 1;
  for (const TableOptions& options : kAllOptions) {
    for (bool centred : {true, false}) {
      h = sweep(NormalFrameGrid::build(*source, {7, 6, 5, centred, options}), h);
      h = sweep(HalfDifferenceGrid::build(*source, {9, 5, 4, 2.0f, centred, options}), h);
      h = sweep(HalfDifferenceGrid::build(*source, {6, 4, 3, 1.0f, centred, options}), h);
    }
  }
  EXPECT_EQ(h, 15474743841743852304u);
}

TEST(TableLookup, ChosenTablesBitForBit) {
  URUSHI_SKIP_OFF_X86_64();
  const BrdfPtr source = preset("gold-metallic-paint3");
  std::uint64_t h = 1;
  for (const TableOptions& options : {kAllOptions[0], kAllOptions[3]}) {
    const auto table = tabulate(*source, 300, options);
    ASSERT_TRUE(table.ok());
    h = sweep(*table, h);
    const auto normal = tabulate_normal_frame(*source, 300, options);
    ASSERT_TRUE(normal.ok());
    h = sweep(*normal, h);
    const auto half = tabulate_half_difference(*source, 300, 2.0f, options);
    ASSERT_TRUE(half.ok());
    h = sweep(*half, h);
  }
  EXPECT_EQ(h, 16168589082622883736u);
}

}  // namespace
}  // namespace urushi
