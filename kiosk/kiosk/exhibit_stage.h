// The makie exhibit as a stage of the kiosk's frame loop: the exhibit's pieces, lights and camera for a pose
// (core/render/exhibit_scene.h) drawn by the ExhibitRenderer, which keeps its sphere maps while the lights stand
// still relative to the camera, and the overlays (zoom buttons, title and caption, frame times) on top.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/render/exhibit_renderer.h"
#include "core/render/exhibit_scene.h"
#include "core/render/quality_governor.h"
#include "kiosk/common/kiosk_settings.h"
#include "kiosk/kiosk/stage.h"

namespace urushi::kiosk {

// The exhibit in `file`, or the built-in one when `file` is empty, as the renderer takes it; `level`, when
// given, replaces the exhibit's quality preset (its target_fps and adaptive stay).
Result<std::unique_ptr<ExhibitScene>> read_exhibit_scene(const std::filesystem::path& file, ThreadPool& pool,
                                                         std::optional<QualityLevel> level = std::nullopt);

// What the command line says about the quality: a level instead of the exhibit's, and whether the governor may
// step it (never headless, where the clock is not the wall clock and the frames must not depend on the machine).
struct StageQuality {
  std::optional<QualityLevel> level;
  bool adaptive = true;
};

class ExhibitStage final : public Stage {
 public:
  ExhibitStage(std::unique_ptr<ExhibitScene> scene, ThreadPool& pool, const KioskSettings& settings, bool adaptive);

  StageWindow window() const override;
  // The exhibit's settings, or the defaults if they are inconsistent.
  InteractionSettings interaction_settings() const override;
  void draw(const Pose& pose, glm::ivec2 size, const FrameOverlay& overlay, ImageRgba8& image) override;
  // The governor (core/render/quality_governor.h) judging the renderer's own time, not the display's wait.
  std::string adapt(double now_s) override;

 private:
  std::unique_ptr<ExhibitScene> scene_;
  ExhibitRenderer renderer_;
  std::optional<QualityGovernor> governor_;  // when the exhibit and the command line let the quality adapt
  double draw_ms_ = 0;
};

// The source of the loop for `file` (empty: the built-in exhibit); while it is broken, the built-in exhibit's
// window.
StageSource exhibit_source(const std::filesystem::path& file, ThreadPool& pool, const KioskSettings& settings,
                           StageQuality quality);

}  // namespace urushi::kiosk
