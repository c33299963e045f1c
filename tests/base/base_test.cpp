#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <thread>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/fast_math.h"
#include "core/base/read_file.h"
#include "core/base/thread_pool.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "base" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ThreadPool, RunsEveryItemExactlyOnce) {
  for (unsigned threads : {1u, 2u, 5u}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (std::size_t count : {0u, 1u, 7u, 1000u}) {
      std::vector<std::atomic<int>> hits(count);
      std::atomic<unsigned> bad_worker{0};
      pool.parallel_for(count, [&](std::size_t i, unsigned worker) {
        hits[i].fetch_add(1);
        if (worker >= threads) bad_worker.fetch_add(1);
      });
      for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1) << i;
      EXPECT_EQ(bad_worker.load(), 0u);
    }
  }
}

TEST(ThreadPool, CanBeReusedManyTimes) {
  ThreadPool pool(3);
  std::atomic<long> sum{0};
  for (int round = 0; round < 500; ++round)
    pool.parallel_for(10, [&](std::size_t i, unsigned) { sum += static_cast<long>(i); });
  EXPECT_EQ(sum.load(), 500L * 45);
}

// Loops back to back (workers awake and polling), after pauses longer than the polling (workers asleep, to be
// woken), and with slow items (the caller asleep until the last one ends): every item of every loop runs
// once, and only in its own loop.
TEST(ThreadPool, EveryLoopRunsItsOwnItemsOnceWhetherThreadsPollOrSleep) {
  ThreadPool pool(3);
  for (int round = 0; round < 300; ++round) {
    const std::size_t count = 1 + static_cast<std::size_t>(round * 7919 % 23);
    std::vector<std::atomic<int>> hits(count);
    pool.parallel_for(count, [&](std::size_t i, unsigned) {
      if (round % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      hits[i].fetch_add(1);
    });
    for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1) << "round " << round << " item " << i;
    if (round % 20 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
}

// A worker that holds on to an item must not hold up the rest of its share: the other threads steal it. Here
// the first item any worker takes waits until every other item has run, which only stealing lets happen.
TEST(ThreadPool, ThreadsStealTheShareOfAThreadThatIsHeldUp) {
  for (unsigned threads : {2u, 4u}) {
    ThreadPool pool(threads);
    const std::size_t count = 64;
    std::atomic<std::size_t> done{0};
    std::atomic<bool> held{false}, timed_out{false};
    pool.parallel_for(count, [&](std::size_t, unsigned worker) {
      if (worker != 0 && !held.exchange(true)) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (done.load() < count - 1)
          if (std::chrono::steady_clock::now() > until) {
            timed_out = true;
            break;
          }
      }
      done.fetch_add(1);
    });
    EXPECT_EQ(done.load(), count);
    EXPECT_FALSE(timed_out.load()) << threads << " threads: a held-up worker's share was not stolen";
  }
}
// Within 3e-7 radians of the double-precision atan2 over all four quadrants, small ratios included, and the
// signed zeros' quadrants exactly as std::atan2 has them.
TEST(FastMath, Atan2PolyIsWithinAnUlpOfPi) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const float y = unit(rng) * (i % 3 == 0 ? 1e-4f : 1.0f), x = unit(rng);
    worst = std::max(worst, std::abs(double{atan2_poly(y, x)} - std::atan2(double{y}, double{x})));
  }
  EXPECT_LT(worst, 3e-7);
  for (float y : {0.0f, -0.0f, 1.0f, -1.0f})
    for (float x : {0.0f, -0.0f, 1.0f, -1.0f, 1e-30f}) {
      EXPECT_FLOAT_EQ(atan2_poly(y, x), std::atan2(y, x)) << y << ", " << x;
      EXPECT_EQ(std::signbit(atan2_poly(y, x)), std::signbit(std::atan2(y, x))) << y << ", " << x;
    }
  EXPECT_TRUE(std::isnan(atan2_poly(NAN, 1.0f)));
  EXPECT_TRUE(std::isnan(atan2_poly(1.0f, NAN)));
}

// The four-lane atan2 is the scalar one lane by lane, to the bit: the BRDF table's coordinates take it, and
// must not change with it.
TEST(FastMath, Atan2LanesIsAtan2PolyBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<float> values = {0.0f, -0.0f, 1.0f, -1.0f, 1e-30f, -1e-30f, 0.41421356f, 1e30f, INFINITY, -INFINITY, NAN};
  for (int i = 0; i < 4000; ++i) values.push_back(unit(rng) * (i % 3 == 0 ? 1e-4f : 1.0f));
  auto bits = [](float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
  };
  int checked = 0;
  for (std::size_t i = 0; i + 3 < values.size(); i += 3) {
    const float y[4] = {values[i], values[i + 1], values[i + 2], values[i + 3]};
    const float x[4] = {values[i + 3], values[i], values[(i * 7) % values.size()], values[i + 1]};
    const simd::f32x4 a = atan2_lanes(simd::f32x4{y[0], y[1], y[2], y[3]}, simd::f32x4{x[0], x[1], x[2], x[3]});
    for (int k = 0; k < 4; ++k) {
      const float scalar = atan2_poly(y[k], x[k]);
      if (std::isnan(scalar)) {
        EXPECT_TRUE(std::isnan(a[k])) << y[k] << ", " << x[k];
      } else {
        EXPECT_EQ(bits(a[k]), bits(scalar)) << y[k] << ", " << x[k];
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 4000);
}

// Within 1 ulp of expf on [−87, 0] (absorption), within 2 on (0, 88] (a BRDF table's log values), and the ends
// clamped; 2^16 floats spread over the range, each end and 0 included.
TEST(FastMath, ExpLanesIsWithinAnUlpOrTwoOfExpf) {
  auto ulps = [](float a, float b) {
    std::int32_t ia, ib;
    std::memcpy(&ia, &a, sizeof ia);
    std::memcpy(&ib, &b, sizeof ib);
    return std::abs(ia - ib);  // both positive
  };
  int worst_negative = 0, worst_positive = 0;
  for (int i = 0; i <= 65536; i += 4) {
    float x[4];
    for (int k = 0; k < 4; ++k) x[k] = -87.0f + 175.0f * static_cast<float>(i + k) / 65536.0f;
    x[0] = i == 0 ? 0.0f : x[0];
    const simd::f32x4 e = exp_lanes(simd::f32x4{x[0], x[1], x[2], x[3]});
    for (int k = 0; k < 4; ++k) {
      if (x[k] > 88.0f) continue;
      int& worst = x[k] <= 0.0f ? worst_negative : worst_positive;
      worst = std::max(worst, ulps(e[k], std::exp(x[k])));
    }
  }
  EXPECT_LE(worst_negative, 1);
  EXPECT_LE(worst_positive, 2);
  const simd::f32x4 ends = exp_lanes(simd::f32x4{-1000.0f, 1000.0f, NAN, 0.0f});
  EXPECT_FLOAT_EQ(ends[0], std::exp(-87.0f));
  EXPECT_FLOAT_EQ(ends[1], std::exp(88.0f));
  EXPECT_FLOAT_EQ(ends[2], std::exp(-87.0f));
  EXPECT_EQ(ends[3], 1.0f);
}

TEST(AtomicFile, WritesAndReplaces) {
  fs::path dir = scratch("writes");
  std::vector<std::byte> a(10, std::byte{1}), b(3, std::byte{2});
  ASSERT_TRUE(write_file_atomically(dir / "f.bin", a).ok());
  ASSERT_TRUE(write_file_atomically(dir / "f.bin", b).ok());
  auto read = read_file(dir / "f.bin");
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(*read, b);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temporary left
}

TEST(AtomicFile, FailureNamesTheFileAndLeavesNothing) {
  fs::path dir = scratch("fails");
  std::vector<std::byte> a(10, std::byte{1});
  Status s = write_file_atomically(dir / "missing-folder" / "f.bin", a);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("missing-folder/f.bin"), std::string::npos);
  EXPECT_EQ(s.error().message.find('\n'), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(AtomicPath, RemovesTheTemporaryUnlessCommitted) {
  fs::path dir = scratch("path");
  fs::path temporary;
  {
    AtomicPath path(dir / "out.exr");
    temporary = path.temporary();
    std::FILE* f = std::fopen(temporary.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fclose(f);
  }
  EXPECT_FALSE(fs::exists(temporary));
  EXPECT_FALSE(fs::exists(dir / "out.exr"));
}

TEST(ReadFile, MissingFileIsAnError) {
  auto r = read_file("/nonexistent/urushi/file");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/nonexistent/urushi/file"), std::string::npos);
}

}  // namespace
}  // namespace urushi
