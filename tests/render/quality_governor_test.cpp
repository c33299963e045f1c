// The frame-rate governor driven by a fake clock and a fake machine: each rung costs a known number of
// milliseconds, times the machine's speed of the moment, with a deterministic jitter.
#include "core/render/quality_governor.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace urushi {
namespace {

// Four rungs: the paper's frame, the coat's transmittance, anisotropy 16, and 4 samples on top.
std::vector<RenderQuality> four_rungs() {
  return quality_ladder(RenderQuality{.samples = 4, .anisotropy = 16, .coat_transmittance = true});
}

struct Simulated {
  std::vector<int> rung_at_second;  // the rung at each whole second
  int changes = 0;
  int downs = 0;
};

// Simulates `seconds` of a kiosk whose frame at rung r costs cost_ms[r] · speed(t) · (1 ± jitter); the clock
// advances by the frame's cost or the display's refresh (60 Hz), whichever is longer.
Simulated simulate(
    QualityGovernor& g, const std::vector<double>& cost_ms, double seconds,
    const std::function<double(double)>& speed = [](double) { return 1.0; }, double jitter = 0.05,
    double spike_every_s = 0) {
  Simulated run;
  std::uint32_t state = 12345;
  double t = 0, next_spike = spike_every_s;
  while (t < seconds) {
    state = state * 1664525u + 1013904223u;
    const double noise = 1.0 + jitter * (static_cast<double>(state >> 8) / 8388608.0 - 1.0);
    double cost = cost_ms[static_cast<std::size_t>(g.rung())] * speed(t) * noise;
    if (spike_every_s > 0 && t >= next_spike) {  // a page fault storm, a log rotation: one frame of 200 ms
      cost = 200;
      next_spike += spike_every_s;
    }
    t += std::max(cost, 1000.0 / 60.0) / 1000.0;
    while (static_cast<double>(run.rung_at_second.size()) < t) run.rung_at_second.push_back(g.rung());
    if (auto step = g.frame(t, cost)) {
      ++run.changes;
      if (step->to < step->from) ++run.downs;
    }
  }
  return run;
}

TEST(QualityLadder, StepsFromTheTopDownToThePapersFrame) {
  const auto ladder = four_rungs();
  ASSERT_EQ(ladder.size(), 4u);
  EXPECT_EQ(ladder.back(), (RenderQuality{.samples = 4, .anisotropy = 16, .coat_transmittance = true}));
  EXPECT_EQ(ladder.front(), RenderQuality{});
  for (std::size_t i = 1; i < ladder.size(); ++i) EXPECT_FALSE(ladder[i] == ladder[i - 1]);
  EXPECT_EQ(quality_ladder(RenderQuality{}).size(), 1u);  // already the bottom: nothing to step down
  EXPECT_EQ(quality_ladder(RenderQuality{.samples = 4}).size(), 2u);
}

// The reflections (issue 21 item 7 names them) go after the shadows and before trilinear filtering.
TEST(QualityLadder, TheReflectionsGoAfterTheShadows) {
  const RenderQuality top{
      .samples = 4, .anisotropy = 16, .shadows = true, .coat_transmittance = true, .reflections = true};
  const auto ladder = quality_ladder(top);
  ASSERT_EQ(ladder.size(), 7u);
  const auto rung = [&](auto has) {
    for (std::size_t i = ladder.size(); i-- > 0;)
      if (!has(ladder[i])) return i;
    return ladder.size();
  };
  const std::size_t no_shadows = rung([](const RenderQuality& q) { return q.shadows; });
  const std::size_t no_reflections = rung([](const RenderQuality& q) { return q.reflections; });
  const std::size_t trilinear = rung([](const RenderQuality& q) { return q.anisotropy > 1; });
  EXPECT_EQ(no_reflections + 1, no_shadows);
  EXPECT_EQ(trilinear + 1, no_reflections);
  EXPECT_FALSE(ladder.front().reflections);
  EXPECT_NE(describe(top).find("reflections on"), std::string::npos) << describe(top);
}

// Every anisotropy above 1 draws alike (docs/fixed_function.md §19), so there is no rung between 16 and trilinear;
// with every light's shadow, the dim lamps lose theirs before all shadows go.
TEST(QualityLadder, AnisotropyGoesStraightToTrilinearAndDimLampsLoseTheirShadowsFirst) {
  const RenderQuality top{.anisotropy = 16, .shadows = true, .shadow_map_size = 512, .shadow_every_light = true};
  const auto ladder = quality_ladder(top);
  ASSERT_EQ(ladder.size(), 4u);
  for (const RenderQuality& q : ladder) EXPECT_TRUE(q.anisotropy == 1 || q.anisotropy == 16) << describe(q);
  const RenderQuality& dim_lamps_off = ladder[2];
  EXPECT_TRUE(dim_lamps_off.shadows);
  EXPECT_FLOAT_EQ(dim_lamps_off.shadow_min_share, 0.09f);
  EXPECT_NE(describe(dim_lamps_off).find("shadows every light 512 above 9 %,"), std::string::npos)
      << describe(dim_lamps_off);
  EXPECT_FALSE(ladder[1].shadows);
}

TEST(QualityGovernor, AFastMachineKeepsTheTop) {
  QualityGovernor g(four_rungs(), {});
  const Simulated run = simulate(g, {4, 5, 7, 10}, 600);
  EXPECT_EQ(run.changes, 0);
  EXPECT_EQ(g.rung(), g.top());
}

TEST(QualityGovernor, ASlowMachineStepsDownUntilItHoldsItsRateAndStaysThere) {
  QualityGovernor g(four_rungs(), {});
  // The top costs 40 ms against a 16.7 ms budget; rung 1 fits (12 ms), rung 2 does not (22 ms).
  const Simulated run = simulate(g, {8, 12, 22, 40}, 3600);
  EXPECT_EQ(g.rung(), 1);
  // Down within seconds of the start, and then at most a handful of retries of rung 2 in an hour, each judged in
  // one window: no oscillation.
  EXPECT_LE(run.rung_at_second.size() > 10 ? run.rung_at_second[10] : -1, 1);
  EXPECT_LE(run.changes, 4);
  int seconds_above = 0;
  for (std::size_t s = 60; s < run.rung_at_second.size(); ++s) seconds_above += run.rung_at_second[s] > 1;
  EXPECT_LE(seconds_above, 10);  // of 3540
}

TEST(QualityGovernor, StepsBackUpWhenTheMachineBecomesFast) {
  QualityGovernor g(four_rungs(), {});
  // Twice as slow for the first five minutes (another program, a hot processor), then its normal speed.
  const auto speed = [](double t) { return t < 300 ? 2.0 : 1.0; };
  const Simulated run = simulate(g, {4, 5, 7, 10}, 900, speed);
  EXPECT_LT(run.rung_at_second[290], g.top());  // 20 ms at the top under the slow machine
  EXPECT_EQ(g.rung(), g.top());
  std::size_t back_at_top = 0;
  for (std::size_t s = 300; s < run.rung_at_second.size(); ++s)
    if (run.rung_at_second[s] == g.top()) {
      back_at_top = s;
      break;
    }
  EXPECT_GT(back_at_top, 0u);
  EXPECT_LE(back_at_top, 300u + 60u);
}

TEST(QualityGovernor, ARungJustOverTheBudgetIsNotRetriedOverAndOver) {
  QualityGovernor g(four_rungs(), {});
  // The top misses by 6 % only, with 10 % jitter: a naive governor would flip between the top two forever.
  const Simulated run = simulate(
      g, {8, 10, 14, 17.7}, 3600, [](double) { return 1.0; }, 0.10);
  EXPECT_EQ(g.rung(), 2);
  EXPECT_LE(run.changes, 3);
}

TEST(QualityGovernor, OneSlowFrameIsNotATrend) {
  QualityGovernor g(four_rungs(), {});
  const Simulated run = simulate(
      g, {4, 5, 7, 10}, 600, [](double) { return 1.0; }, 0.05, 7.0);
  EXPECT_EQ(run.changes, 0);
}

TEST(QualityGovernor, NothingFitsMeansTheBottom) {
  QualityGovernor g(four_rungs(), {});
  const Simulated run = simulate(g, {30, 40, 50, 60}, 600);
  EXPECT_EQ(g.rung(), 0);
  EXPECT_LE(run.changes, 2);
}

TEST(QualityGovernor, TheLogLineSaysWhatItChoseAndWhy) {
  QualityGovernor g(four_rungs(), {});
  std::optional<GovernorStep> step;
  for (double t = 0; !step && t < 60; t += 0.04) step = g.frame(t, 40);
  ASSERT_TRUE(step);
  const std::string line = g.describe_step(*step);
  EXPECT_NE(line.find("quality down to samples 1, anisotropy"), std::string::npos) << line;
  EXPECT_NE(line.find("frames took 40.0 ms (90th percentile), the budget is 16.7 ms at 60 fps"), std::string::npos)
      << line;
}

}  // namespace
}  // namespace urushi
