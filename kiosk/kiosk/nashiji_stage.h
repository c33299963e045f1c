// The kiosk's nashiji stage (issue 8): the built-in nashiji lid — or an exhibit's nashiji pieces
// (exhibit_nashiji.h) — ray traced with its explicit flakes, rendered progressively so that the kiosk stays
// responsive — a fast pass (half resolution, one sample per pixel) in the frame the visitor moves the piece,
// then, while it stands still, the full-resolution picture in bands of rows frame after frame, first with one
// sample per pixel and then with KioskSettings::nashiji_refined_samples, each band replacing what was there.
// Optionally a stereo pair side by side, each eye squeezed to half the width, as 3D displays take it.
//
// The work per frame is a fixed number of samples (not a time), so headless frames are the same on any machine.
#pragma once

#include <filesystem>
#include <memory>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/image/image.h"
#include "core/interaction/settings.h"
#include "core/nashiji/builtin_nashiji.h"
#include "kiosk/common/kiosk_settings.h"
#include "kiosk/kiosk/stage.h"

namespace urushi::kiosk {

class NashijiStage final : public Stage {
 public:
  // The built-in lid, or `scene` (the curved pieces of an exhibit: orbit limits then about its home distance,
  // and the exhibit's frame size); `stereo`: the two eyes side by side.
  static Result<std::unique_ptr<NashijiStage>> make(ThreadPool& pool, const KioskSettings& settings, bool stereo);
  static Result<std::unique_ptr<NashijiStage>> make(ThreadPool& pool, const KioskSettings& settings, bool stereo,
                                                    NashijiScene scene, float home_yaw_deg, glm::ivec2 frame_size);
  ~NashijiStage() override;

  StageWindow window() const override;
  InteractionSettings interaction_settings() const override;
  // The next frame, with the work of one refining frame about half a full frame's rays at one sample: a
  // refining frame costs about what a fast pass does, so the kiosk answers a touch within a frame or two. No
  // overlays: nothing is drawn over the flakes.
  void draw(const Pose& pose, glm::ivec2 size, const FrameOverlay& overlay, ImageRgba8& image) override;

  // The frame for `pose` at `size`: after a change of pose (or size, or stereo) the fast pass, else the next
  // band of refinement; `samples_per_frame` bounds the work (rays) of one refining frame.
  void frame(const Pose& pose, glm::ivec2 size, bool stereo, long samples_per_frame, ImageRgba8& out);

 private:
  NashijiStage() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The source of the loop: the built-in lid when `file` is empty, else the exhibit's nashiji pieces.
StageSource nashiji_source(const std::filesystem::path& file, ThreadPool& pool, const KioskSettings& settings,
                           bool stereo);

}  // namespace urushi::kiosk
