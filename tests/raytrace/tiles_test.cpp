// The frame loop: stratified samples inside their pixel, pictures bit-identical at 1 and 3 threads and stored
// top-down, and progress reported once per tile, in order, from any thread.
#include "core/raytrace/tiles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace urushi {
namespace {

TEST(Tiles, OneSampleIsThePixelCentre) {
  std::vector<glm::vec2> s;
  pixel_samples(7, 3, 1, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0], glm::vec2(7.5f, 3.5f));
}

TEST(Tiles, SquareCountsAreJitteredGrids) {
  for (int n : {2, 3, 4, 8}) {
    std::vector<glm::vec2> s;
    pixel_samples(12, 40, n * n, s);
    ASSERT_EQ(s.size(), static_cast<std::size_t>(n * n));
    std::set<std::pair<int, int>> cells;
    for (glm::vec2 p : s) {
      const glm::vec2 local = (p - glm::vec2(12.0f, 40.0f)) * static_cast<float>(n);
      ASSERT_TRUE(local.x >= 0 && local.x < n && local.y >= 0 && local.y < n);
      cells.insert({static_cast<int>(local.x), static_cast<int>(local.y)});
    }
    EXPECT_EQ(cells.size(), static_cast<std::size_t>(n * n)) << "one sample per cell";
  }
}

TEST(Tiles, OtherCountsAreNRooks) {
  for (int spp : {2, 3, 5, 7, 12}) {
    std::vector<glm::vec2> s;
    pixel_samples(100, 9, spp, s);
    std::set<int> columns, rows;
    for (glm::vec2 p : s) {
      const glm::vec2 local = (p - glm::vec2(100.0f, 9.0f)) * static_cast<float>(spp);
      ASSERT_TRUE(local.x >= 0 && local.x < spp && local.y >= 0 && local.y < spp);
      columns.insert(static_cast<int>(local.x));
      rows.insert(static_cast<int>(local.y));
    }
    EXPECT_EQ(columns.size(), static_cast<std::size_t>(spp));
    EXPECT_EQ(rows.size(), static_cast<std::size_t>(spp));
  }
}

// Jitter is not a constant offset: over many pixels a stratum's samples cover it evenly (mean near its
// centre).
TEST(Tiles, JitterIsUniformOverPixels) {
  glm::dvec2 sum(0.0);
  int count = 0;
  std::vector<glm::vec2> s;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      pixel_samples(x, y, 4, s);
      sum += glm::dvec2(s[0] - glm::vec2(x, y));  // the lower-left cell [0, ½)²
      ++count;
    }
  }
  const glm::dvec2 mean = sum / static_cast<double>(count);
  EXPECT_NEAR(mean.x, 0.25, 0.01);  // σ of the mean: 0.5/√12/64 ≈ 0.002
  EXPECT_NEAR(mean.y, 0.25, 0.01);
}

ImageRgbaF render(unsigned threads, int spp, std::vector<std::size_t>* progress = nullptr) {
  ThreadPool pool(threads);
  return render_tiles(
      pool, 75, 41, spp,
      [](int x, int y, std::span<const glm::vec2> samples, unsigned) {
        glm::vec2 sum(0.0f);
        for (glm::vec2 p : samples) sum += glm::sin(p * 0.37f);
        return RgbaF{sum.x, sum.y, static_cast<float>(x), static_cast<float>(y)};
      },
      [progress](std::size_t done, std::size_t total) {
        EXPECT_EQ(total, 15u);  // 5 × 3 tiles of 16
        if (progress) progress->push_back(done);
      });
}

TEST(Tiles, PicturesAreIdenticalAtAnyThreadCountAndTopDown) {
  for (int spp : {1, 5, 16}) {
    const ImageRgbaF one = render(1, spp), three = render(3, spp);
    EXPECT_TRUE(one == three) << spp << " spp";
    // Window row 0 (the bottom) is the image's last row.
    EXPECT_EQ(one.at(10, 40).a, 0.0f);
    EXPECT_EQ(one.at(10, 0).a, 40.0f);
    EXPECT_EQ(one.at(74, 0).b, 74.0f);
  }
}

TEST(Tiles, ProgressCountsEveryTileOnceInOrder) {
  std::vector<std::size_t> progress;
  (void)render(3, 4, &progress);
  ASSERT_EQ(progress.size(), 15u);
  for (std::size_t i = 0; i < progress.size(); ++i) EXPECT_EQ(progress[i], i + 1);
}

}  // namespace
}  // namespace urushi
