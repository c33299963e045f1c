// The makie exhibit as a stage of the kiosk's frame loop: the exhibit's pieces, lights and camera for a pose
// (core/render/exhibit_scene.h) drawn by the ExhibitRenderer, which keeps its sphere maps while the lights stand
// still relative to the camera, and the overlays (zoom buttons, title and caption, frame times) on top.
#pragma once

#include <filesystem>
#include <memory>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/render/exhibit_renderer.h"
#include "core/render/exhibit_scene.h"
#include "kiosk/common/kiosk_settings.h"
#include "kiosk/kiosk/stage.h"

namespace urushi::kiosk {

// The exhibit in `file`, or the built-in one when `file` is empty, as the renderer takes it.
Result<std::unique_ptr<ExhibitScene>> read_exhibit_scene(const std::filesystem::path& file, ThreadPool& pool);

class ExhibitStage final : public Stage {
 public:
  ExhibitStage(std::unique_ptr<ExhibitScene> scene, ThreadPool& pool, const KioskSettings& settings);

  StageWindow window() const override;
  // The exhibit's settings, or the defaults if they are inconsistent.
  InteractionSettings interaction_settings() const override;
  void draw(const Pose& pose, glm::ivec2 size, const FrameOverlay& overlay, ImageRgba8& image) override;

 private:
  std::unique_ptr<ExhibitScene> scene_;
  ExhibitRenderer renderer_;
};

// The source of the loop for `file` (empty: the built-in exhibit); while it is broken, the built-in exhibit's
// window.
StageSource exhibit_source(const std::filesystem::path& file, ThreadPool& pool, const KioskSettings& settings);

}  // namespace urushi::kiosk
