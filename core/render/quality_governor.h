// The frame-rate governor (issue 21, item 7): a kiosk on a slower machine steps its picture down, feature by
// feature, until it holds its frame rate, and steps back up when it can. It never decides on one frame: a
// ladder of qualities from the exhibit's own (the top) down to the paper's one pass (the bottom) is climbed on
// what a whole window of frames measured, on an external clock, so that tests drive it with a fake one.
//
// How it avoids oscillation:
//  - a rung is judged by the 90th percentile of its frames' costs over `window_s`, after `settle_s` in which a
//    change's first frames (sphere maps remade, caches cold) are not judged; one slow frame is not a trend;
//  - going down is immediate when the window misses the budget; going up needs a prediction that the rung above
//    fits within `headroom` of the budget: the current cost times the ratio between the two rungs' costs as they
//    were last measured near each other, which the machine's speed scales out of (a rung never measured is
//    predicted at `unknown_step_ratio` times the current);
//  - a rung that was left because it missed the budget is not tried again for `hold_s`, doubled after each
//    failure up to `max_hold_s`; the count is forgiven once the rung has held for `forgive_s`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/render/render_quality.h"

namespace urushi {

// From `top` down to the paper's frame, each rung one feature cheaper than the one above, in the order of the
// least picture gained per millisecond first. Rung 0 is the bottom; back() is `top`. Never empty.
std::vector<RenderQuality> quality_ladder(const RenderQuality& top);

// "samples 4, anisotropy 16, shadows every light 1024, coat transmittance on", for the log.
std::string describe(const RenderQuality& quality);

struct GovernorSettings {
  double target_fps = 60;  // the budget is 1000 / target_fps ms a frame
  double settle_s = 1.0;   // after a change, not judged
  double window_s = 2.0;   // judged over this long, and over at least min_frames frames
  int min_frames = 10;
  double headroom = 0.85;           // step up only when the rung above is predicted within this share of budget
  double unknown_step_ratio = 2.0;  // a rung never measured is predicted at this times the one below
  double hold_s = 15;               // before a rung that failed is tried again; doubled each failure
  double max_hold_s = 960;
  double forgive_s = 120;  // a rung that held this long forgets its failures
};

// One change of rung, for the kiosk's log.
struct GovernorStep {
  int from = 0, to = 0;
  double measured_ms = 0;  // the window's 90th percentile
  double budget_ms = 0;
};

class QualityGovernor {
 public:
  // Starts at the top of the ladder.
  QualityGovernor(std::vector<RenderQuality> ladder, GovernorSettings settings);

  // One frame, `cost_ms` of drawing (not waiting for the display), finished at `now_s`. A change of rung takes
  // effect from the next frame.
  std::optional<GovernorStep> frame(double now_s, double cost_ms);

  const RenderQuality& quality() const { return ladder_[static_cast<std::size_t>(rung_)]; }
  int rung() const { return rung_; }
  int top() const { return static_cast<int>(ladder_.size()) - 1; }
  const std::vector<RenderQuality>& ladder() const { return ladder_; }
  double budget_ms() const { return 1000.0 / settings_.target_fps; }
  // "quality down to samples 1, anisotropy 16, shadows every light 1024, coat transmittance on (rung 6 of 7):
  // frames took 21.3 ms (90th percentile), the budget is 16.7 ms at 60 fps".
  std::string describe_step(const GovernorStep& step) const;

 private:
  struct Rung {
    std::optional<double> cost_ms;         // its last window's 90th percentile
    std::optional<double> ratio_to_below;  // cost / the rung below's cost, measured next to each other
    int failures = 0;
    double hold_until = -1e300;
  };
  void change_to(int rung, double now_s);

  std::vector<RenderQuality> ladder_;
  GovernorSettings settings_;
  std::vector<Rung> rungs_;
  int rung_ = 0;
  double since_ = 0;  // when the current rung began
  bool started_ = false;
  double window_start_ = 0;  // after settling
  std::vector<double> window_;
  std::optional<double> previous_cost_;  // the last window's cost of the rung we came from, and which
  int previous_rung_ = -1;
};

}  // namespace urushi
