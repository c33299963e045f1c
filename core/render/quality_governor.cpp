#include "core/render/quality_governor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace urushi {
namespace {

// The 90th percentile by the nearest-rank rule: with fewer than ten frames, the slowest.
double percentile90(std::vector<double> costs) {
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(costs.size()))) - 1;
  std::nth_element(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(rank), costs.end());
  return costs[rank];
}

std::string number(double value, const char* format) {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// " above 9 %": the lamps' least share that casts a shadow.
std::string above_share(float share) {
  return " above " + std::to_string(static_cast<int>(std::lround(share * 100.0f))) + " %";
}

}  // namespace

std::vector<RenderQuality> quality_ladder(const RenderQuality& top) {
  // Each step makes one feature cheaper, in the order of the least picture gained per millisecond first
  // (docs/fidelity.md). A step that changes nothing for this top is skipped. Anisotropy goes from 16 straight to
  // trilinear: llvmpipe's filter, and ours, draws every value above 1 alike (docs/fixed_function.md §19), so a
  // rung at 4 would cost and show the same. The dim lamps' shadows go at a share of 0.09 (the built-in exhibit's
  // light from the camera, 8 %: +0.03 ΔE on the lacquer, docs/fidelity.md "Shadows").
  using Step = void (*)(RenderQuality&);
  static constexpr Step kSteps[] = {
      [](RenderQuality& q) { q.samples = 1; },
      [](RenderQuality& q) { q.shadow_map_size = q.shadows ? std::min(q.shadow_map_size, 512) : q.shadow_map_size; },
      [](RenderQuality& q) {
        if (q.shadows && q.shadow_every_light && q.shadow_min_share < kShadowMinShare)
          q.shadow_min_share = kShadowMinShare;
      },
      [](RenderQuality& q) { q.shadows = false; },
      [](RenderQuality& q) { q.reflections = false; },
      [](RenderQuality& q) { q.anisotropy = 1; },
      [](RenderQuality& q) { q.coat_transmittance = false; },
  };
  std::vector<RenderQuality> down{top};
  for (Step step : kSteps) {
    RenderQuality next = down.back();
    step(next);
    if (!(next == down.back())) down.push_back(next);
  }
  return {down.rbegin(), down.rend()};
}

std::string describe(const RenderQuality& q) {
  return "samples " + std::to_string(q.samples) + ", anisotropy " + std::to_string(q.anisotropy) + ", shadows " +
         (q.shadows ? (q.shadow_every_light ? "every light " : "key light ") + std::to_string(q.shadow_map_size) +
                          (q.shadow_every_light && q.shadow_min_share > 0.0f ? above_share(q.shadow_min_share) : "")
                    : std::string("off")) +
         ", coat transmittance " + (q.coat_transmittance ? "on" : "off") + ", reflections " +
         (q.reflections ? "on" : "off");
}

QualityGovernor::QualityGovernor(std::vector<RenderQuality> ladder, GovernorSettings settings)
    : ladder_(ladder.empty() ? std::vector<RenderQuality>{RenderQuality{}} : std::move(ladder)),
      settings_(settings),
      rungs_(ladder_.size()),
      rung_(top()) {}

void QualityGovernor::change_to(int rung, double now_s) {
  previous_rung_ = rung_;
  previous_cost_ = rungs_[static_cast<std::size_t>(rung_)].cost_ms;
  rung_ = rung;
  since_ = now_s;
  window_start_ = now_s + settings_.settle_s;
  window_.clear();
}

std::optional<GovernorStep> QualityGovernor::frame(double now_s, double cost_ms) {
  if (!started_) {
    started_ = true;
    since_ = now_s;
    window_start_ = now_s + settings_.settle_s;
  }
  if (now_s < window_start_ || !std::isfinite(cost_ms) || cost_ms < 0) return std::nullopt;
  window_.push_back(cost_ms);
  if (now_s - window_start_ < settings_.window_s || static_cast<int>(window_.size()) < settings_.min_frames)
    return std::nullopt;

  const double cost = percentile90(window_);
  window_.clear();
  window_start_ = now_s;
  Rung& here = rungs_[static_cast<std::size_t>(rung_)];
  here.cost_ms = cost;
  // The ratio between neighbours, from two windows next to each other in time: the machine's speed, which may
  // swing 2× within minutes, is nearly the same in both and cancels.
  if (previous_cost_ && std::abs(previous_rung_ - rung_) == 1) {
    const int upper = std::max(previous_rung_, rung_);
    const double upper_cost = upper == rung_ ? cost : *previous_cost_;
    const double lower_cost = upper == rung_ ? *previous_cost_ : cost;
    if (lower_cost > 0) rungs_[static_cast<std::size_t>(upper)].ratio_to_below = upper_cost / lower_cost;
  }
  previous_cost_.reset();
  if (now_s - since_ >= settings_.forgive_s) here.failures = 0;

  const double budget = budget_ms();
  const auto ratio = [&](int r) {
    return rungs_[static_cast<std::size_t>(r)].ratio_to_below.value_or(settings_.unknown_step_ratio);
  };
  if (cost > budget && rung_ > 0) {
    // Down at once, as far as the ratios predict is needed: a kiosk that misses its rate stutters meanwhile.
    int to = rung_ - 1;
    for (double predicted = cost / ratio(rung_); to > 0 && predicted > budget; --to) predicted /= ratio(to);
    ++here.failures;
    here.hold_until = now_s + std::min(settings_.hold_s * std::ldexp(1.0, here.failures - 1), settings_.max_hold_s);
    GovernorStep step{rung_, to, cost, budget};
    change_to(to, now_s);
    return step;
  }
  if (rung_ < top()) {
    const Rung& above = rungs_[static_cast<std::size_t>(rung_ + 1)];
    if (now_s >= above.hold_until && cost * ratio(rung_ + 1) <= settings_.headroom * budget) {
      GovernorStep step{rung_, rung_ + 1, cost, budget};
      change_to(rung_ + 1, now_s);
      return step;
    }
  }
  return std::nullopt;
}

std::string QualityGovernor::describe_step(const GovernorStep& step) const {
  return std::string("quality ") + (step.to < step.from ? "down" : "up") + " to " +
         describe(ladder_[static_cast<std::size_t>(step.to)]) + " (rung " + std::to_string(step.to + 1) + " of " +
         std::to_string(ladder_.size()) + "): frames took " + number(step.measured_ms, "%.1f") +
         " ms (90th percentile), the budget is " + number(step.budget_ms, "%.1f") + " ms at " +
         number(settings_.target_fps, "%g") + " fps";
}

}  // namespace urushi
