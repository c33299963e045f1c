#include "kiosk/kiosk/exhibit_stage.h"

#include <chrono>

#include "core/exhibit/builtin.h"
#include "core/exhibit/parse.h"
#include "kiosk/common/exceptions.h"
#include "kiosk/kiosk/overlays.h"

namespace urushi::kiosk {
namespace {

StageWindow window_of(const Exhibit& e) {
  return {e.kiosk.frame_size, e.title.empty() ? "urushi" : e.title, e.kiosk.fullscreen, e.kiosk.frame_time_overlay};
}

}  // namespace

Result<std::unique_ptr<ExhibitScene>> read_exhibit_scene(const std::filesystem::path& file, ThreadPool& pool,
                                                         std::optional<QualityLevel> level) {
  Result<Exhibit> exhibit = file.empty() ? Result<Exhibit>(builtin_exhibit()) : read_exhibit(file);
  if (!exhibit) return exhibit.error();
  if (level) exhibit->quality = at_level(exhibit->quality, *level);
  auto loaded = load_exhibit(*exhibit);
  if (!loaded) return loaded.error();
  return ExhibitScene::make(std::move(*loaded), pool);
}

ExhibitStage::ExhibitStage(std::unique_ptr<ExhibitScene> scene, ThreadPool& pool, const KioskSettings& settings,
                           bool adaptive)
    : scene_(std::move(scene)), renderer_(pool, settings.sphere_map_size, scene_->coat()) {
  const Quality& q = scene_->exhibit().quality;
  if (adaptive && q.adaptive) {
    GovernorSettings governing;
    governing.target_fps = q.target_fps;
    governor_.emplace(quality_ladder(scene_->look().quality), governing);
  }
}

StageWindow ExhibitStage::window() const {
  return window_of(scene_->exhibit());
}

InteractionSettings ExhibitStage::interaction_settings() const {
  InteractionSettings settings = scene_->interaction_settings();
  if (!check_settings(settings)) settings = InteractionSettings{};
  return settings;
}

void ExhibitStage::draw(const Pose& pose, glm::ivec2 size, const FrameOverlay& overlay, ImageRgba8& image) {
  const SceneView v = scene_->view(pose, size.x, size.y);
  const auto pieces = scene_->pieces(pose);
  RenderLook look = scene_->look(pose, v);
  if (governor_) look.quality = governor_->quality();
  const auto start = std::chrono::steady_clock::now();
  renderer_.render(pieces, scene_->lights(pose, v), v.view, v.projection, look, size.x, size.y, image);
  draw_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  draw_overlays(image, scene_->exhibit(), overlay.zoom_buttons, overlay.frame_times, renderer_.last_times(),
                overlay.frame_ms);
}

std::string ExhibitStage::adapt(double now_s) {
  if (!governor_) return {};
  const auto step = governor_->frame(now_s, draw_ms_);
  return step ? governor_->describe_step(*step) : std::string();
}

StageSource exhibit_source(const std::filesystem::path& file, ThreadPool& pool, const KioskSettings& settings,
                           StageQuality quality) {
  StageSource source;
  // A stage that throws while it is made (a raised texture budget that the machine cannot hold) is a broken
  // file like any other: the error card, not the end of the kiosk.
  source.load = [file, &pool, &settings, quality]() -> Result<std::unique_ptr<Stage>> {
    return cli::errors_from_exceptions(
        file.empty() ? "built-in exhibit" : file.string(), [&]() -> Result<std::unique_ptr<Stage>> {
          auto scene = read_exhibit_scene(file, pool, quality.level);
          if (!scene) return scene.error();
          return std::unique_ptr<Stage>(
              std::make_unique<ExhibitStage>(std::move(*scene), pool, settings, quality.adaptive));
        });
  };
  source.broken = window_of(builtin_exhibit());
  source.card_without_display = true;
  return source;
}

}  // namespace urushi::kiosk
