// The kiosk's nashiji piece (issue 8): the built-in nashiji lid — or an exhibit's nashiji pieces (exhibit_nashiji.h)
// — ray traced with its explicit flakes, rendered
// progressively so that the kiosk stays responsive — a fast pass (half resolution, one sample per pixel) in the
// frame the visitor moves the piece, then, while it stands still, the full-resolution picture in bands of rows
// frame after frame, first with one sample per pixel and then with kRefinedSamples, each band replacing what was
// there. Optionally a stereo pair side by side, each eye squeezed to half the width, as 3D displays take it.
//
// The work per frame is a fixed number of samples (not a time), so headless frames are the same on any machine.
#pragma once

#include <memory>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/image/image.h"
#include "core/interaction/settings.h"
#include "core/nashiji/builtin_nashiji.h"

namespace urushi::kiosk {

inline constexpr int kRefinedSamples = 16;

class NashijiStage {
 public:
  // The built-in lid, or `scene` (the curved pieces of an exhibit: orbit limits then about its home distance).
  static Result<std::unique_ptr<NashijiStage>> make(ThreadPool& pool);
  static Result<std::unique_ptr<NashijiStage>> make(ThreadPool& pool, NashijiScene scene, float home_yaw_deg = 0.0f);
  ~NashijiStage();

  InteractionSettings interaction_settings() const;

  // The frame for `pose` at `size`: after a change of pose (or size, or stereo) the fast pass, else the next
  // band of refinement; `samples_per_frame` bounds the work (rays) of one refining frame.
  void frame(const Pose& pose, glm::ivec2 size, bool stereo, long samples_per_frame, ImageRgba8& out);

  // 0 fast pass, 1 full resolution at one sample, 2 refined; and the rows done of the current level.
  int level() const;
  bool refined() const;

 private:
  NashijiStage() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace urushi::kiosk
