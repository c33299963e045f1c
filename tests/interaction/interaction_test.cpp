// The attract/interaction state machine with a fake clock: the visitor recording of fixtures/interaction
// replayed through 30 attract → interact → idle-reset cycles, limits under extreme gestures and long frames,
// a spin that resumes and hands over without a jump, every zoom gesture, the light gesture, the quit chord,
// and recordings (round trip, bad files).
#include "core/interaction/interaction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "core/interaction/recording.h"

namespace urushi {
namespace {

using K = InputEvent::Kind;
using S = InteractionState;
}  // namespace
void PrintTo(InteractionState state, std::ostream* out) {
  *out << state_name(state);
}
namespace {

const std::filesystem::path kFixtures = std::filesystem::path(URUSHI_FIXTURES) / "interaction";

// The settings the fixture recording was made for: a 1280×720 window with zoom buttons on the right edge. The
// home pose is not the default one, so that "back home" cannot pass by accident.
InteractionSettings test_settings() {
  InteractionSettings s;
  s.home = Pose{-20, 12, 3.5, 10, -5};
  s.zoom_buttons = {ZoomButton{1188, 528, 64, 64, false}, ZoomButton{1188, 608, 64, 64, true}};
  return s;
}

InputEvent pointer(K kind, double t, int id, float x, float y) {
  InputEvent e;
  e.kind = kind;
  e.time_s = t;
  e.pointer = id;
  e.x = x;
  e.y = y;
  return e;
}
InputEvent key(K kind, double t, Key k, unsigned modifiers = 0, int code = 0) {
  InputEvent e;
  e.kind = kind;
  e.time_s = t;
  e.key = k;
  e.modifiers = modifiers;
  e.code = code;
  return e;
}
InputEvent scroll(double t, float notches) {
  InputEvent e;
  e.kind = K::kScroll;
  e.time_s = t;
  e.y = notches;
  return e;
}

// A deterministic frame clock: mostly 60 Hz with jitter, sometimes a 2 s stall (a slow frame on a busy
// kiosk).
class FakeClock {
 public:
  explicit FakeClock(double start, std::uint32_t seed = 1) : now_(start), state_(seed) {}
  double now() const { return now_; }
  double tick() {
    state_ = state_ * 1664525u + 1013904223u;
    const unsigned r = state_ >> 24;
    now_ += r == 0 ? 2.0 : (1.0 + (r % 7) * 0.1) / 60.0;
    return now_;
  }

 private:
  double now_;
  std::uint32_t state_;
};

bool within_limits(const Pose& p, const PoseLimits& l) {
  const bool yaw_ok = l.yaw_limited ? (p.yaw >= l.min_yaw && p.yaw <= l.max_yaw) : (p.yaw >= -180 && p.yaw < 180);
  return yaw_ok && p.pitch >= l.min_pitch && p.pitch <= l.max_pitch && p.distance >= l.min_distance &&
         p.distance <= l.max_distance && std::abs(p.light_yaw) <= l.max_light_yaw &&
         p.light_pitch >= l.min_light_pitch && p.light_pitch <= l.max_light_pitch;
}

double angle_between(double a, double b) {
  return std::abs(wrap_degrees(a - b));
}

std::vector<InputEvent> visitor() {
  Result<std::vector<InputEvent>> events = read_recording(kFixtures / "visitor.txt");
  EXPECT_TRUE(events.ok()) << (events.ok() ? "" : events.error().message);
  return events.ok() ? std::move(events).value() : std::vector<InputEvent>{};
}

// ---------------------------------------------------------------------------------------------------------------

TEST(Settings, DefaultsAreValidAndBadOnesNameTheSetting) {
  EXPECT_TRUE(check_settings(InteractionSettings{}).ok());
  EXPECT_TRUE(check_settings(test_settings()).ok());
  InteractionSettings s;
  s.home.pitch = 80;
  ASSERT_FALSE(check_settings(s).ok());
  EXPECT_NE(check_settings(s).error().message.find("home pose"), std::string::npos);
  s = {};
  s.idle_timeout_s = 2;
  ASSERT_FALSE(check_settings(s).ok());
  EXPECT_NE(check_settings(s).error().message.find("idle timeout"), std::string::npos);
  s = {};
  s.quit.modifiers = kShift;
  ASSERT_FALSE(check_settings(s).ok());
  EXPECT_NE(check_settings(s).error().message.find("quit chord"), std::string::npos);
  s = {};
  s.resume_delay_s = NAN;
  EXPECT_FALSE(check_settings(s).ok());
  s = {};
  s.limits.min_distance = 5;
  s.limits.max_distance = 4;
  EXPECT_FALSE(check_settings(s).ok());
}

TEST(Attract, TurnsAtTheAttractSpeedAfterEasingIn) {
  const InteractionSettings s;
  Interaction machine(s, 100.0);
  const InteractionFrame& start = machine.update(100.0, {});
  EXPECT_EQ(start.pose, s.home);
  EXPECT_EQ(start.auto_yaw_velocity, 0.0);
  // The closed form of the eased spin: half the ease-in time at full speed, then full speed.
  const InteractionFrame& f = machine.update(110.0, {});
  EXPECT_NEAR(f.pose.yaw, wrap_degrees(5.6 * (0.5 * s.spin_ease_in_s + (10.0 - s.spin_ease_in_s))), 1e-9);
  EXPECT_DOUBLE_EQ(f.auto_yaw_velocity, 5.6);
  EXPECT_EQ(f.state, S::kAttract);
  Pose rest = f.pose;
  rest.yaw = s.home.yaw;
  EXPECT_EQ(rest, s.home);  // only the yaw turns
  // A full turn in 360 / 5.6 s, wrapped into [-180, 180).
  const double before = machine.update(200.0, {}).pose.yaw;
  const double after = machine.update(200.0 + 360.0 / 5.6, {}).pose.yaw;
  EXPECT_LT(angle_between(before, after), 1e-9);
  EXPECT_GE(after, -180.0);
  EXPECT_LT(after, 180.0);
}

TEST(Attract, AutomaticMotionIsTheSameAtAnyFrameRate) {
  const InteractionSettings s = test_settings();
  Interaction fine(s, 0.0), coarse(s, 0.0);
  for (int i = 1; i <= 6000; ++i) fine.update(i / 60.0, {});
  coarse.update(100.0, {});
  EXPECT_EQ(fine.pose(), coarse.pose());  // bit for bit: the spin is a closed form of time
}

TEST(Attract, LimitedYawSwingsBetweenTheLimits) {
  InteractionSettings s;
  s.limits.yaw_limited = true;
  s.limits.min_yaw = -30;
  s.limits.max_yaw = 30;
  Interaction machine(s, 0.0);
  double lowest = 0, highest = 0;
  for (int i = 1; i <= 60 * 60; ++i) {
    const Pose& p = machine.update(i / 30.0, {}).pose;
    ASSERT_TRUE(within_limits(p, s.limits)) << p.yaw;
    lowest = std::min(lowest, p.yaw);
    highest = std::max(highest, p.yaw);
  }
  EXPECT_NEAR(lowest, -30, 0.2);
  EXPECT_NEAR(highest, 30, 0.2);
}

// The test: 30 cycles of attract → the recorded visitor → resumed spin → idle return → attract. After
// every reset the machine must be exactly at home and indistinguishable from one started at that moment: the
// two are driven side by side through the next cycle and must agree bit for bit on every frame.
TEST(Cycles, ThirtyVisitorsEachLeaveNothingBehind) {
  const InteractionSettings s = test_settings();
  const std::vector<InputEvent> session = visitor();
  ASSERT_GT(session.size(), 600u);
  ReplaySource replay(session);
  FakeClock clock(0.0, 7);
  Interaction machine(s, 0.0);
  EXPECT_EQ(machine.update(0.0, {}).pose, s.home);
  Interaction fresh = machine;  // the reference: a machine started at the last reset
  int resets = 0;
  for (int cycle = 0; cycle < 30; ++cycle) {
    const double visitor_arrives = clock.now() + 5.0 + cycle * 0.37;  // some attract first
    replay.restart(visitor_arrives);
    std::vector<S> visited;
    bool reset = false;
    while (!reset) {
      const double before = clock.now();
      const double now = clock.tick();
      const std::span<const InputEvent> events = replay.take_until(now);
      Interaction at_reset = machine;  // to stop the clock at the reset's own instant
      const InteractionFrame& f = machine.update(now, events);
      const InteractionFrame& g = fresh.update(now, events);
      ASSERT_EQ(f.pose, g.pose) << "cycle " << cycle << " t " << now;
      ASSERT_EQ(f.state, g.state);
      ASSERT_TRUE(within_limits(f.pose, s.limits));
      for (const StateChange& c : f.changes) {
        ASSERT_GE(c.time_s, before);
        ASSERT_LE(c.time_s, now);
        if (visited.empty()) visited.push_back(c.from);
        ASSERT_EQ(c.from, visited.back());
        visited.push_back(c.to);
        if (c.to == S::kAttract) {
          reset = true;
          ++resets;
          EXPECT_EQ(at_reset.update(c.time_s, events).pose, s.home);
          EXPECT_EQ(at_reset.state(), S::kAttract);
          EXPECT_FALSE(at_reset.light_mode());
          EXPECT_EQ(at_reset.update(c.time_s, {}).auto_yaw_velocity, 0.0);
          fresh = Interaction(s, c.time_s);
          fresh.update(now, {});
          ASSERT_EQ(fresh.pose(), machine.pose());
        }
      }
      ASSERT_LT(now, visitor_arrives + 200.0) << "no reset in cycle " << cycle;
    }
    ASSERT_TRUE(replay.finished());
    // The recording pauses twice for longer than the resume delay (13.2–18 s and after the Home key,
    // 20.1–24 s), so the spin resumes and the visitor interrupts it twice; the last pause runs into the idle
    // timeout.
    const std::vector<S> expected = {S::kAttract,     S::kInteractive, S::kSpinning,  S::kInteractive, S::kSpinning,
                                     S::kInteractive, S::kSpinning,    S::kReturning, S::kAttract};
    EXPECT_EQ(visited, expected) << "cycle " << cycle;
  }
  EXPECT_EQ(resets, 30);
}

// The same recording cut into frames three different ways ends in the same pose and passes the same states at
// the same times (the drags are sums of the same deltas; only float rounding of held-key integration may
// differ).
TEST(Cycles, FrameRateDoesNotChangeTheOutcome) {
  const InteractionSettings s = test_settings();
  const std::vector<InputEvent> session = visitor();
  const auto run = [&](auto&& next_time, std::vector<StateChange>& changes, std::vector<Pose>& checkpoints) {
    ReplaySource replay(session, 1.0);
    Interaction machine(s, 0.0);
    double now = 0;
    double checkpoint = 1.0;
    while (now < 130.0) {
      now = std::min(next_time(now), 130.0);
      while (checkpoint <= now && checkpoint < 130) {
        // Pose at exact checkpoint times, by updating a copy to the checkpoint.
        Interaction copy = machine;
        checkpoints.push_back(copy.update(checkpoint, replay.take_until(-1)).pose);
        checkpoint += 1.0;
      }
      const InteractionFrame& f = machine.update(now, replay.take_until(now));
      changes.insert(changes.end(), f.changes.begin(), f.changes.end());
    }
    checkpoints.push_back(machine.pose());
  };
  std::vector<StateChange> a, b, c;
  std::vector<Pose> pa, pb, pc;
  run([](double t) { return t + 1.0 / 60.0; }, a, pa);
  run([](double t) { return t + 1.0 / 7.0; }, b, pb);
  FakeClock clock(0.0, 3);
  run([&](double) { return clock.tick(); }, c, pc);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].to, b[i].to);
    EXPECT_EQ(a[i].to, c[i].to);
    EXPECT_NEAR(a[i].time_s, b[i].time_s, 1e-9);
    EXPECT_NEAR(a[i].time_s, c[i].time_s, 1e-9);
  }
  EXPECT_EQ(pa.back(), pb.back());  // back home and in attract: bit for bit
  EXPECT_EQ(pa.back(), pc.back());
}

// ---------------------------------------------------------------------------------------------------------------

TEST(Limits, HoldUnderExtremeDragsWheelAndPinch) {
  InteractionSettings s = test_settings();
  s.limits.yaw_limited = true;
  s.limits.min_yaw = -45;
  s.limits.max_yaw = 45;
  Interaction machine(s, 0.0);
  const float far = 1e7f;
  std::vector<InputEvent> events = {pointer(K::kPointerDown, 0.1, 0, 640, 360),
                                    pointer(K::kPointerMove, 0.2, 0, far, far)};
  Pose p = machine.update(0.2, events).pose;
  EXPECT_EQ(p.yaw, 45);
  EXPECT_EQ(p.pitch, s.limits.max_pitch);
  // Immediately back the other way: no stored overshoot to unwind first.
  p = machine.update(0.3, std::vector{pointer(K::kPointerMove, 0.3, 0, far - 4, far)}).pose;
  EXPECT_EQ(p.yaw, 45 - 4 * s.drag_deg_per_px);
  p = machine.update(0.4, std::vector{pointer(K::kPointerMove, 0.4, 0, -far, -far)}).pose;
  EXPECT_EQ(p.yaw, -45);
  EXPECT_EQ(p.pitch, s.limits.min_pitch);
  machine.update(0.5, std::vector{pointer(K::kPointerUp, 0.5, 0, -far, -far)});
  EXPECT_EQ(machine.update(0.6, std::vector{scroll(0.6, 1e9f)}).pose.distance, s.limits.min_distance);
  EXPECT_EQ(machine.update(0.7, std::vector{scroll(0.7, -1e9f)}).pose.distance, s.limits.max_distance);
  // Fingers on top of each other, then a screen apart.
  events = {pointer(K::kPointerDown, 0.8, 0, 600, 300), pointer(K::kPointerDown, 0.8, 1, 600, 300),
            pointer(K::kPointerMove, 0.9, 1, 1e6f, 300)};
  EXPECT_EQ(machine.update(0.9, events).pose.distance, s.limits.min_distance);
  // Garbage coordinates are ignored, not propagated.
  events = {pointer(K::kPointerMove, 1.0, 0, NAN, INFINITY), scroll(1.0, NAN)};
  p = machine.update(1.0, events).pose;
  EXPECT_TRUE(within_limits(p, s.limits));
  EXPECT_TRUE(std::isfinite(p.distance));
}

TEST(Limits, LongFramesNeitherOvershootNorSkipStates) {
  const InteractionSettings s = test_settings();
  Interaction machine(s, 0.0);
  // Hold right and plus, then a 2 s frame: the turn is exact, the zoom stops at its limit.
  std::vector<InputEvent> events = {key(K::kKeyDown, 1.0, Key::kRight), key(K::kKeyDown, 1.0, Key::kPlus)};
  machine.update(1.0, events);
  const Pose before = machine.pose();
  Pose p = machine.update(3.0, {}).pose;
  EXPECT_NEAR(angle_between(p.yaw, before.yaw + 2.0 * s.key_turn_deg_s), 0, 1e-9);
  EXPECT_EQ(p.distance, std::max(s.limits.min_distance, before.distance * std::exp(-2.0 * s.key_zoom_per_s)));
  events = {key(K::kKeyUp, 4.0, Key::kRight), key(K::kKeyUp, 4.0, Key::kPlus)};
  machine.update(4.0, events);
  // One 200 s stall passes every deadline in order, each at its own time.
  const InteractionFrame& f = machine.update(204.0, {});
  ASSERT_EQ(f.changes.size(), 3u);
  EXPECT_EQ(f.changes[0].to, S::kSpinning);
  EXPECT_DOUBLE_EQ(f.changes[0].time_s, 4.0 + s.resume_delay_s);
  EXPECT_EQ(f.changes[1].to, S::kReturning);
  EXPECT_DOUBLE_EQ(f.changes[1].time_s, 4.0 + s.idle_timeout_s);
  EXPECT_EQ(f.changes[2].to, S::kAttract);
  EXPECT_DOUBLE_EQ(f.changes[2].time_s, 4.0 + s.idle_timeout_s + s.return_duration_s);
  // The attract spin then runs from home for the rest of the frame, exactly as a fresh machine's would.
  Interaction fresh(s, f.changes[2].time_s);
  EXPECT_EQ(f.pose, fresh.update(204.0, {}).pose);
}

TEST(Limits, AStuckFingerCannotHoldTheKioskForever) {
  const InteractionSettings s = test_settings();
  Interaction machine(s, 0.0);
  machine.update(1.0, std::vector{pointer(K::kPointerDown, 1.0, 0, 500, 500)});
  EXPECT_EQ(machine.update(60.0, {}).state, S::kInteractive);  // held: no spin
  const InteractionFrame& f = machine.update(1.0 + s.idle_timeout_s + s.return_duration_s, {});
  ASSERT_EQ(f.changes.size(), 2u);
  EXPECT_EQ(f.changes[0].to, S::kReturning);
  EXPECT_EQ(f.changes[1].to, S::kAttract);
  EXPECT_EQ(f.pose, s.home);
  // The finger, still there, moves: it is taken up from where it is, without a jump.
  const Pose p = machine.update(200.0, std::vector{pointer(K::kPointerMove, 200.0, 0, 900, 900)}).pose;
  EXPECT_EQ(machine.state(), S::kInteractive);
  EXPECT_EQ(p.pitch, s.home.pitch);
}

// ---------------------------------------------------------------------------------------------------------------

// After the last input the piece stays still for the resume delay, then the spin starts from that pose with
// zero velocity and eases in; the idle return starts with the spin's velocity. Sampled every millisecond.
TEST(Resume, SpinResumesAndHandsOverWithoutAJump) {
  const InteractionSettings s = test_settings();
  Interaction machine(s, 0.0);
  std::vector<InputEvent> events = {pointer(K::kPointerDown, 1.0, 0, 100, 100),
                                    pointer(K::kPointerMove, 1.5, 0, 300, 140),
                                    pointer(K::kPointerUp, 2.0, 0, 300, 140)};
  machine.update(2.0, events);
  const Pose held = machine.pose();
  EXPECT_NE(held.yaw, s.home.yaw);
  const double resume = 2.0 + s.resume_delay_s;
  EXPECT_EQ(machine.update(resume - 1e-6, {}).pose, held);  // still until the delay has passed
  EXPECT_EQ(machine.update(resume - 1e-6, {}).state, S::kInteractive);

  const double dt = 1e-3;
  double previous_yaw = held.yaw, previous_velocity = 0;
  double worst_mismatch = 0, worst_velocity_step = 0;
  int handovers = 0;
  for (double t = resume; t < 2.0 + s.idle_timeout_s + s.return_duration_s + 1.0; t += dt) {
    const InteractionFrame& f = machine.update(t, {});
    // No jump: each millisecond's step is what the reported velocity predicts (trapezoid rule), through the
    // resume, the handover to the return, and the arrival home.
    const double step = wrap_degrees(f.pose.yaw - previous_yaw);
    worst_mismatch = std::max(worst_mismatch, std::abs(step - 0.5 * (f.auto_yaw_velocity + previous_velocity) * dt));
    worst_velocity_step = std::max(worst_velocity_step, std::abs(f.auto_yaw_velocity - previous_velocity));
    if (f.state == S::kSpinning) {
      EXPECT_GE(f.auto_yaw_velocity, previous_velocity - 1e-12);  // rises monotonically to full speed
      EXPECT_LE(f.auto_yaw_velocity, s.attract_speed_deg_s + 1e-12);
      Pose rest = f.pose;
      rest.yaw = held.yaw;
      EXPECT_EQ(rest, held);  // only the yaw moves
    }
    for (const StateChange& c : f.changes) {
      if (c.to == S::kReturning) {
        ++handovers;
        EXPECT_NEAR(f.auto_yaw_velocity, s.attract_speed_deg_s, 0.2);  // the glide starts at the spin's speed
      }
      if (c.to == S::kAttract) {
        ++handovers;
        // ...and arrives at rest: 1 ms before, the velocity is at most the glide's deceleration × 1 ms.
        EXPECT_LT(std::abs(previous_velocity), 0.15);
      }
    }
    previous_yaw = f.pose.yaw;
    previous_velocity = f.auto_yaw_velocity;
  }
  EXPECT_EQ(handovers, 2);
  // A jump of even 0.01° would show here; the trapezoid rule's own error is ~ jerk × dt³, far smaller. The
  // velocity changes by at most the largest acceleration (the return glide's 6·180°/3² s⁻² plus its start
  // velocity's share) per millisecond.
  EXPECT_LT(worst_mismatch, 1e-4);
  EXPECT_LT(worst_velocity_step, 0.15);
}

// Touching the piece during the spin or the glide home stops it where it is: the pose of the touch's instant.
TEST(Resume, TheVisitorTakesThePieceWhereItIs) {
  const InteractionSettings s = test_settings();
  // The last input at 1 s: the spin resumes at 4 s, the return glide runs from 91 s to 94 s, attract after.
  const struct {
    double touch;
    S state;
  } cases[] = {{10.0, S::kSpinning}, {92.5, S::kReturning}, {100.0, S::kAttract}};
  for (const auto& c : cases) {
    Interaction machine(s, 0.0);
    machine.update(1.0, std::vector{scroll(1.0, 1)});
    Interaction untouched = machine;
    const InteractionFrame& before = untouched.update(c.touch, {});
    ASSERT_EQ(before.state, c.state);
    ASSERT_NE(before.auto_yaw_velocity, 0.0);
    const InteractionFrame& f = machine.update(c.touch + 5.0, std::vector{pointer(K::kPointerDown, c.touch, 0, 9, 9)});
    EXPECT_EQ(f.pose, before.pose) << c.touch;
    EXPECT_EQ(f.state, S::kInteractive);
    EXPECT_EQ(f.auto_yaw_velocity, 0.0);
  }
}

TEST(Resume, HomeKeyGlidesHomeAndStaysInteractive) {
  const InteractionSettings s = test_settings();
  Interaction machine(s, 0.0);
  std::vector<InputEvent> events = {
      pointer(K::kPointerDown, 1.0, 0, 100, 100), pointer(K::kPointerMove, 1.1, 0, 400, 0),
      pointer(K::kPointerUp, 1.2, 0, 400, 0),     scroll(1.3, 2),
      key(K::kKeyDown, 1.4, Key::kHome),          key(K::kKeyUp, 1.5, Key::kHome)};
  machine.update(1.5, events);
  EXPECT_NE(machine.pose(), s.home);
  const InteractionFrame& f = machine.update(1.4 + s.return_duration_s, {});
  EXPECT_EQ(f.pose, s.home);
  EXPECT_EQ(f.state, S::kInteractive);
}

// ---------------------------------------------------------------------------------------------------------------

TEST(Zoom, PinchFollowsTheSeparationRatioWithinLimits) {
  const InteractionSettings s = test_settings();
  Interaction machine(s, 1.0);
  const double d0 = s.home.distance;
  std::vector<InputEvent> events = {pointer(K::kPointerDown, 1.0, 0, 500, 300),
                                    pointer(K::kPointerDown, 1.0, 1, 600, 300),
                                    pointer(K::kPointerMove, 1.1, 1, 620, 300)};  // 100 → 120 px
  const Pose p = machine.update(1.1, events).pose;
  EXPECT_NEAR(p.distance, d0 * 100.0 / 120.0, 1e-9);
  EXPECT_EQ(p.yaw, s.home.yaw);  // a pinch does not rotate
  EXPECT_EQ(p.pitch, s.home.pitch);
  // Pinching back to 100 px restores the distance; closing to 10 px stops at the far limit.
  EXPECT_NEAR(machine.update(1.2, std::vector{pointer(K::kPointerMove, 1.2, 1, 600, 300)}).pose.distance, d0, 1e-9);
  EXPECT_EQ(machine.update(1.3, std::vector{pointer(K::kPointerMove, 1.3, 1, 510, 300)}).pose.distance,
            s.limits.max_distance);
  // Lift one finger: the other does nothing until it lifts too.
  const Pose lifted = machine.update(1.4, std::vector{pointer(K::kPointerUp, 1.4, 0, 500, 300)}).pose;
  EXPECT_EQ(machine.update(1.5, std::vector{pointer(K::kPointerMove, 1.5, 1, 900, 700)}).pose, lifted);
}

TEST(Zoom, ButtonsStepOnATapAndZoomWhileHeld) {
  const InteractionSettings s = test_settings();
  Interaction machine(s, 1.0);
  const double d0 = s.home.distance;
  // The zoom-in button at (1188, 608, 64, 64): a tap zooms one step; dragging on it does not rotate.
  std::vector<InputEvent> events = {pointer(K::kPointerDown, 1.0, 0, 1200, 620),
                                    pointer(K::kPointerMove, 1.05, 0, 1250, 660)};
  Pose p = machine.update(1.05, events).pose;
  EXPECT_NEAR(p.distance, d0 / (1 + s.button_zoom_step), 1e-12);
  EXPECT_EQ(p.yaw, s.home.yaw);
  // Held 1 s more: continuous zoom for the part past the repeat delay.
  p = machine.update(2.0, {}).pose;
  EXPECT_NEAR(p.distance,
              d0 / (1 + s.button_zoom_step) * std::exp(-s.button_zoom_per_s * (1.0 - s.button_repeat_delay_s)), 1e-9);
  machine.update(2.0, std::vector{pointer(K::kPointerUp, 2.0, 0, 1250, 660)});
  // The zoom-out button held for a long time stops at the far limit.
  machine.update(3.0, std::vector{pointer(K::kPointerDown, 3.0, 0, 1200, 540)});
  EXPECT_EQ(machine.update(30.0, {}).pose.distance, s.limits.max_distance);
  machine.update(30.0, std::vector{pointer(K::kPointerUp, 30.0, 0, 1200, 540)});
  // The wheel: notches in log space, so in and out cancel.
  const double d1 = machine.pose().distance;
  machine.update(31.0, std::vector{scroll(31.0, -3)});
  EXPECT_NEAR(machine.pose().distance, d1, 1e-12);  // already at the far limit
  machine.update(31.1, std::vector{scroll(31.1, 2)});
  EXPECT_NEAR(machine.pose().distance, d1 / std::pow(1 + s.wheel_zoom_per_notch, 2), 1e-12);
  machine.update(31.2, std::vector{scroll(31.2, -2)});
  EXPECT_NEAR(machine.pose().distance, d1, 1e-12);
}

// ---------------------------------------------------------------------------------------------------------------

TEST(Light, SecondGesturesMoveOnlyTheLight) {
  const InteractionSettings s = test_settings();
  const auto piece_unchanged = [&](const Pose& p) {
    // The distance only to rounding: two fingers' moves arrive one at a time, so the separation changes in
    // between.
    return p.yaw == s.home.yaw && p.pitch == s.home.pitch && std::abs(p.distance - s.home.distance) < 1e-12;
  };
  {  // secondary mouse button: right and up
    Interaction machine(s, 1.0);
    std::vector<InputEvent> events = {pointer(K::kPointerDown, 1.0, 1, 300, 300),
                                      pointer(K::kPointerMove, 1.1, 1, 340, 280)};
    const InteractionFrame& f = machine.update(1.1, events);
    EXPECT_TRUE(piece_unchanged(f.pose));
    EXPECT_DOUBLE_EQ(f.pose.light_yaw, s.home.light_yaw + 40 * s.light_deg_per_px);
    EXPECT_DOUBLE_EQ(f.pose.light_pitch, s.home.light_pitch + 20 * s.light_deg_per_px);
    EXPECT_TRUE(f.light_moved);
    EXPECT_FALSE(machine.update(1.2, {}).light_moved);
  }
  {  // two fingers moving together: light only, no zoom
    Interaction machine(s, 1.0);
    std::vector<InputEvent> events = {
        pointer(K::kPointerDown, 1.0, 0, 300, 300), pointer(K::kPointerDown, 1.0, 1, 400, 300),
        pointer(K::kPointerMove, 1.1, 0, 330, 320), pointer(K::kPointerMove, 1.1, 1, 430, 320)};
    const Pose p = machine.update(1.1, events).pose;
    EXPECT_TRUE(piece_unchanged(p)) << p.distance;
    EXPECT_NEAR(p.light_yaw, s.home.light_yaw + 30 * s.light_deg_per_px, 1e-9);
    EXPECT_NEAR(p.light_pitch, s.home.light_pitch - 20 * s.light_deg_per_px, 1e-9);
  }
  {  // L, then arrows; Escape gives the arrows back to the piece
    Interaction machine(s, 1.0);
    std::vector<InputEvent> events = {key(K::kKeyDown, 1.0, Key::kLight), key(K::kKeyUp, 1.0, Key::kLight),
                                      key(K::kKeyDown, 1.0, Key::kUp), key(K::kKeyUp, 1.5, Key::kUp)};
    Pose p = machine.update(2.0, events).pose;
    EXPECT_TRUE(piece_unchanged(p));
    EXPECT_NEAR(p.light_pitch, s.home.light_pitch + 0.5 * s.key_turn_deg_s, 1e-9);
    events = {key(K::kKeyDown, 2.0, Key::kEscape), key(K::kKeyDown, 2.0, Key::kRight),
              key(K::kKeyUp, 2.5, Key::kRight)};
    p = machine.update(2.5, events).pose;
    EXPECT_NEAR(p.light_pitch, s.home.light_pitch + 0.5 * s.key_turn_deg_s, 1e-9);
    EXPECT_NEAR(p.yaw, s.home.yaw + 0.5 * s.key_turn_deg_s, 1e-9);
  }
}

TEST(Quit, OnlyTheOperatorChordAsksToQuit) {
  const InteractionSettings s = test_settings();  // control+alt+shift+Q
  Interaction machine(s, 0.0);
  const unsigned chord = kControl | kAlt | kShift;
  const InputEvent not_quit[] = {key(K::kKeyDown, 1, Key::kQ), key(K::kKeyDown, 1, Key::kQ, kControl),
                                 key(K::kKeyDown, 1, Key::kQ, chord | kSuper), key(K::kKeyDown, 1, Key::kEscape, chord),
                                 key(K::kKeyDown, 1, Key::kEscape)};
  for (const InputEvent& e : not_quit) EXPECT_FALSE(machine.update(1, std::span(&e, 1)).quit_requested);
  InputEvent close;
  close.kind = K::kClose;
  const InteractionFrame& c = machine.update(2, std::span(&close, 1));
  EXPECT_FALSE(c.quit_requested);
  EXPECT_TRUE(c.close_requested);

  Interaction attract(s, 0.0);
  const InputEvent quit = key(K::kKeyDown, 3, Key::kQ, chord);
  const InteractionFrame& q = attract.update(3, std::span(&quit, 1));
  EXPECT_TRUE(q.quit_requested);
  EXPECT_EQ(q.state, S::kAttract);                     // the operator's chord is not a visitor
  EXPECT_FALSE(attract.update(4, {}).quit_requested);  // reported once

  InteractionSettings other = s;
  other.quit = QuitChord{Key::kOther, 290, kControl | kAlt};  // e.g. F1
  Interaction f1(other, 0.0);
  const InputEvent wrong_code = key(K::kKeyDown, 1, Key::kOther, kControl | kAlt, 291);
  const InputEvent right_code = key(K::kKeyDown, 1, Key::kOther, kControl | kAlt, 290);
  EXPECT_FALSE(f1.update(1, std::span(&wrong_code, 1)).quit_requested);
  EXPECT_TRUE(f1.update(1, std::span(&right_code, 1)).quit_requested);
}

// ---------------------------------------------------------------------------------------------------------------

std::vector<InputEvent> every_kind() {
  std::vector<InputEvent> events;
  InputEvent resize;
  resize.kind = K::kResize;
  resize.time_s = 0.1;
  resize.x = 1920;
  resize.y = 1080;
  events.push_back(resize);
  events.push_back(pointer(K::kPointerDown, 0.1 + 1e-12, 0, 0.1f, -3.0e-7f));
  events.push_back(pointer(K::kPointerMove, 1.0 / 3.0, 3, 1234.5678f, 1e30f));
  events.push_back(pointer(K::kPointerUp, 2.0 / 3.0, 9, -0.0f, 7));
  events.push_back(scroll(1.5, -0.333333f));
  events.push_back(key(K::kKeyDown, 2, Key::kQ, kControl | kAlt | kShift | kSuper));
  events.push_back(key(K::kKeyUp, 2, Key::kOther, kAlt, -17));
  for (Key k : {Key::kLeft, Key::kRight, Key::kUp, Key::kDown, Key::kPlus, Key::kMinus, Key::kLight, Key::kHome,
                Key::kOverlay, Key::kEscape})
    events.push_back(key(K::kKeyDown, 3, k, kShift));
  InputEvent close;
  close.kind = K::kClose;
  close.time_s = 1e6 + 0.1;
  events.push_back(close);
  return events;
}

bool same_bits(float a, float b) {
  return std::signbit(a) == std::signbit(b) && a == b;
}

void expect_same(const std::vector<InputEvent>& a, const std::vector<InputEvent>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind) << i;
    EXPECT_EQ(a[i].time_s, b[i].time_s) << i;
    EXPECT_TRUE(same_bits(a[i].x, b[i].x) && same_bits(a[i].y, b[i].y)) << i;
    const bool keyed = a[i].kind == K::kKeyDown || a[i].kind == K::kKeyUp;
    if (a[i].kind == K::kPointerDown || a[i].kind == K::kPointerMove || a[i].kind == K::kPointerUp) {
      EXPECT_EQ(a[i].pointer, b[i].pointer) << i;
    }
    if (keyed) {
      EXPECT_EQ(a[i].key, b[i].key) << i;
      EXPECT_EQ(a[i].modifiers, b[i].modifiers) << i;
      if (a[i].key == Key::kOther) {
        EXPECT_EQ(a[i].code, b[i].code) << i;
      }
    }
  }
}

TEST(Recording, RoundTripIsExact) {
  const std::vector<InputEvent> events = every_kind();
  const std::filesystem::path path = std::filesystem::path(URUSHI_TEST_OUTPUT) / "interaction-roundtrip.txt";
  ASSERT_TRUE(write_recording(path, events).ok());
  Result<std::vector<InputEvent>> back = read_recording(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_same(events, *back);
  // The text is stable: writing what was read gives the same bytes.
  EXPECT_EQ(format_recording(*back), format_recording(events));
  // The fixture, too, reads and writes back unchanged.
  std::ifstream in(kFixtures / "visitor.txt", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(format_recording(visitor()), text);
}

TEST(Recording, CommentsBlankLinesAndCrLfAreAccepted) {
  const std::string text = "# made by hand\r\n\r\nurushi-input 1\r\n  # a pause\r\n0.5\tdown 0 10 20\r\n1 close\r\n";
  Result<std::vector<InputEvent>> events = parse_recording(text, "hand.txt");
  ASSERT_TRUE(events.ok()) << events.error().message;
  ASSERT_EQ(events->size(), 2u);
  EXPECT_EQ((*events)[0].kind, K::kPointerDown);
  EXPECT_EQ((*events)[0].y, 20.0f);
  EXPECT_EQ((*events)[1].kind, K::kClose);
}

TEST(Recording, BadRecordingsNameTheFileTheLineAndTheProblem) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"", "r.txt: empty: not an urushi input recording"},
      {"hello\n", "r.txt:1: not an urushi input recording"},
      {"urushi-input 2\n", "r.txt:1: recording format version 2 is not supported"},
      {"urushi-input 1\n1 tap 0 1 2\n", "r.txt:2: unknown event kind \"tap\""},
      {"urushi-input 1\n2 close\n1 close\n", "r.txt:3: time 1 goes back"},
      {"urushi-input 1\nsoon close\n", "r.txt:2: bad time \"soon\""},
      {"urushi-input 1\nnan close\n", "r.txt:2: bad time \"nan\""},
      {"urushi-input 1\n1\n", "r.txt:2: missing event kind"},
      {"urushi-input 1\n1 down 0 1\n", "r.txt:2: too few fields for down (expected: time down pointer x y)"},
      {"urushi-input 1\n1 close now\n", "r.txt:2: too many fields for close"},
      {"urushi-input 1\n1 down 10 1 2\n", "r.txt:2: bad pointer \"10\""},
      {"urushi-input 1\n1 move 0 1 inf\n", "r.txt:2: bad y \"inf\""},
      {"urushi-input 1\n1 move 0 1x 2\n", "r.txt:2: bad x \"1x\""},
      {"urushi-input 1\n1 key_down space -\n", "r.txt:2: unknown key \"space\""},
      {"urushi-input 1\n1 key_down other:x -\n", "r.txt:2: unknown key \"other:x\""},
      {"urushi-input 1\n1 key_down q ctrl+alt\n", "r.txt:2: unknown modifier \"ctrl\""},
      {"urushi-input 1\n1 key_down q control+\n", "r.txt:2: unknown modifier \"\""},
      {"urushi-input 1\n1 resize -1 5\n", "r.txt:2: negative window size"},
  };
  for (const Case& c : cases) {
    Result<std::vector<InputEvent>> r = parse_recording(c.text, "r.txt");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().message.rfind(c.message, 0), 0u) << r.error().message;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  }
  // Files: the path is named.
  Result<std::vector<InputEvent>> bad = read_recording(kFixtures / "bad_order.txt");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("bad_order.txt:4: time"), std::string::npos) << bad.error().message;
  Result<std::vector<InputEvent>> missing = read_recording(kFixtures / "no-such-recording.txt");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no-such-recording.txt: cannot open"), std::string::npos);
}

TEST(Recording, ReplayHandsEachEventOutOnceInOrder) {
  ReplaySource replay(every_kind(), 100.0);
  EXPECT_TRUE(replay.take_until(100.0).empty());
  const std::span<const InputEvent> first = replay.take_until(100.1);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].kind, K::kResize);
  EXPECT_DOUBLE_EQ(first[0].time_s, 100.1);
  EXPECT_EQ(replay.take_until(102.0).size(), 6u);
  EXPECT_TRUE(replay.take_until(102.0).empty());  // never twice
  EXPECT_FALSE(replay.finished());
  EXPECT_EQ(replay.take_until(1e9).size(), every_kind().size() - 7);
  EXPECT_TRUE(replay.finished());
  EXPECT_DOUBLE_EQ(replay.end_time_s(), 1e6 + 100.1);
}

}  // namespace
}  // namespace urushi
