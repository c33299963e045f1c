#include "kiosk/kiosk/nashiji_stage.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <optional>

#include "core/nashiji/exhibit_nashiji.h"
#include "core/nashiji/stereo.h"
#include "core/render/tone_map.h"
#include "kiosk/common/exceptions.h"

namespace urushi::kiosk {
namespace {

// The projection restricted to window rows [row0, row1) of a picture `height` rows high: NDC y of that band
// stretched to [−1, 1], so that its pixel centres are exactly the full picture's.
glm::mat4 band_projection(const glm::mat4& projection, int row0, int row1, int height) {
  const float y0 = -1.0f + 2.0f * static_cast<float>(row0) / static_cast<float>(height);
  const float y1 = -1.0f + 2.0f * static_cast<float>(row1) / static_cast<float>(height);
  glm::mat4 s(1.0f);
  s[1][1] = 2.0f / (y1 - y0);
  s[3][1] = -(y1 + y0) / (y1 - y0);
  return s * projection;
}

}  // namespace

struct NashijiStage::Impl {
  ThreadPool* pool = nullptr;
  KioskSettings settings;
  bool stereo_asked = false;  // --stereo; `stereo` below is that of the picture being refined
  glm::ivec2 frame_size{0};   // the window's
  NashijiScene scene;
  std::unique_ptr<NashijiTracer> tracer;
  ToneMapper tone{0.0f, ToneCurve::kAces};
  std::optional<Pose> shown;
  glm::ivec2 size{0};
  bool stereo = false;
  int level = 0, next_row = 0;
  float home_yaw = 0.0f;  // the scene's yaw at the visitor's pose 0 (an exhibit's home yaw)

  struct Eye {
    glm::mat4 view, projection;
    int x0, width;  // where in the frame
  };
  std::vector<Eye> eyes(const Pose& pose) const {
    const glm::mat4 view = nashiji_view(scene, home_yaw - static_cast<float>(pose.yaw), static_cast<float>(pose.pitch),
                                        static_cast<float>(pose.distance));
    const float d = static_cast<float>(pose.distance);
    const float near = std::max(0.005f, d * 0.2f), far = d * 4.0f + 1.0f;
    const float aspect = static_cast<float>(size.x) / static_cast<float>(size.y);
    if (!stereo) return {{view, glm::perspective(glm::radians(scene.fov_deg), aspect, near, far), 0, size.x}};
    StereoRig rig;
    rig.convergence_m = d;
    // Each eye keeps the full frame's aspect squeezed into half its width: a side-by-side 3D display stretches
    // each half back.
    const auto [left, right] = stereo_views(view, scene.fov_deg, aspect, near, far, rig);
    return {{left.view, left.projection, 0, size.x / 2},
            {right.view, right.projection, size.x / 2, size.x - size.x / 2}};
  }

  // The lights turn with the piece: the visitor turns the lid, not the room.
  void turn_lights(const Pose& pose) {
    std::vector<TraceLight> lights = scene.lights;
    const glm::mat3 turn(glm::rotate(glm::mat4(1.0f), glm::radians(static_cast<float>(-pose.yaw)), glm::vec3(0, 1, 0)));
    for (TraceLight& l : lights) {
      l.direction = turn * l.direction;
      l.position = turn * l.position;
    }
    [[maybe_unused]] const Status turned = tracer->set_lights(std::move(lights));
    assert(turned.ok());  // as many lights as the scene's, which making the tracer accepted
  }
};

Result<std::unique_ptr<NashijiStage>> NashijiStage::make(ThreadPool& pool, const KioskSettings& settings, bool stereo) {
  return make(pool, settings, stereo, builtin_nashiji_scene(), 0.0f, settings.nashiji_frame_size);
}

Result<std::unique_ptr<NashijiStage>> NashijiStage::make(ThreadPool& pool, const KioskSettings& settings, bool stereo,
                                                         NashijiScene scene, float home_yaw_deg,
                                                         glm::ivec2 frame_size) {
  std::unique_ptr<NashijiStage> stage(new NashijiStage);
  stage->impl_ = std::make_unique<Impl>();
  Impl& m = *stage->impl_;
  m.pool = &pool;
  m.settings = settings;
  m.stereo_asked = stereo;
  m.frame_size = frame_size;
  m.scene = std::move(scene);
  m.home_yaw = home_yaw_deg;
  NashijiOptions options;
  auto tracer = make_nashiji_tracer(m.scene, options, pool);
  if (!tracer) return tracer.error();
  m.tracer = std::move(*tracer);
  return stage;
}

NashijiStage::~NashijiStage() = default;

StageWindow NashijiStage::window() const {
  return {impl_->frame_size, "urushi: nashiji", true, false};
}

InteractionSettings NashijiStage::interaction_settings() const {
  const NashijiLimits& limits = impl_->settings.nashiji_limits;
  InteractionSettings s;
  s.home = Pose{0.0, impl_->scene.pitch_deg, impl_->scene.distance, 0.0, 0.0};
  if (impl_->scene.surfaces.empty()) {
    s.limits.min_pitch = limits.lid_min_pitch;
    s.limits.max_pitch = limits.lid_max_pitch;
    s.limits.min_distance = limits.lid_min_distance;
    s.limits.max_distance = limits.lid_max_distance;
  } else {
    // A curved piece is seen from the side too, and zoomed about its home distance.
    s.limits.min_pitch = limits.curved_min_pitch;
    s.limits.max_pitch = limits.curved_max_pitch;
    s.limits.min_distance = limits.curved_min_distance * impl_->scene.distance;
    s.limits.max_distance = limits.curved_max_distance * impl_->scene.distance;
  }
  // An exhibit's home may lie outside the stage's own orbit (any pitch in [-89, 89] is a valid exhibit): the
  // limits widen to hold it, so the idle reset can return there.
  s.limits.min_pitch = std::min(s.limits.min_pitch, s.home.pitch);
  s.limits.max_pitch = std::max(s.limits.max_pitch, s.home.pitch);
  s.limits.min_distance = std::min(s.limits.min_distance, s.home.distance);
  s.limits.max_distance = std::max(s.limits.max_distance, s.home.distance);
  // No turntable: the lid stands still until touched, so that it refines to its full quality; its sparkle
  // changes as the visitor turns it.
  s.attract_speed_deg_s = 0.0;
  if (!check_settings(s)) s = InteractionSettings{};
  return s;
}

void NashijiStage::draw(const Pose& pose, glm::ivec2 size, const FrameOverlay&, ImageRgba8& image) {
  frame(pose, size, impl_->stereo_asked, static_cast<long>(size.x) * size.y / 2, image);
}

void NashijiStage::frame(const Pose& pose, glm::ivec2 size, bool stereo, long samples_per_frame, ImageRgba8& out) {
  Impl& m = *impl_;
  ThreadPool& pool = *m.pool;
  const bool moved = !m.shown || !(*m.shown == pose) || m.size != size || m.stereo != stereo;
  if (out.width() != size.x || out.height() != size.y) out = ImageRgba8(size.x, size.y);
  if (moved) {
    m.shown = pose;
    m.size = size;
    m.stereo = stereo;
    m.turn_lights(pose);
    // The fast pass: half resolution, one sample, each pixel shown as a 2×2 block.
    m.tracer->set_samples_per_pixel(1);
    for (const Impl::Eye& eye : m.eyes(pose)) {
      const int w = std::max(1, eye.width / 2), h = std::max(1, size.y / 2);
      const ImageRgba8 small = m.tone.apply(m.tracer->render(eye.view, eye.projection, w, h, pool));
      for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < eye.width; ++x)
          out.at(eye.x0 + x, y) = small.at(std::min(w - 1, x / 2), std::min(h - 1, y / 2));
    }
    m.level = 1;
    m.next_row = 0;
    return;
  }
  if (m.level > 2) return;  // refined: the picture stands
  const int spp = m.level == 1 ? 1 : m.settings.nashiji_refined_samples;
  m.tracer->set_samples_per_pixel(spp);
  const long per_row = static_cast<long>(size.x) * spp;
  const int rows = static_cast<int>(std::clamp<long>(samples_per_frame / std::max(1L, per_row), 1, size.y));
  // Bands are counted in window rows (bottom up, as the tracer's camera), written top-down into the picture.
  const int row0 = m.next_row, row1 = std::min(size.y, row0 + rows);
  for (const Impl::Eye& eye : m.eyes(pose)) {
    const glm::mat4 band = band_projection(eye.projection, row0, row1, size.y);
    const ImageRgba8 part = m.tone.apply(m.tracer->render(eye.view, band, eye.width, row1 - row0, pool));
    for (int y = 0; y < row1 - row0; ++y)
      for (int x = 0; x < eye.width; ++x) out.at(eye.x0 + x, size.y - row1 + y) = part.at(x, y);
  }
  m.next_row = row1;
  if (m.next_row >= size.y) {
    ++m.level;
    m.next_row = 0;
  }
}

StageSource nashiji_source(const std::filesystem::path& file, ThreadPool& pool, const KioskSettings& settings,
                           bool stereo) {
  StageSource source;
  // As exhibit_source: an exception while the stage is made is the error card, not the end of the kiosk.
  source.load = [file, &pool, &settings, stereo]() -> Result<std::unique_ptr<Stage>> {
    const std::string where = file.empty() ? "built-in nashiji" : file.string();
    Result<std::unique_ptr<NashijiStage>> stage =
        cli::errors_from_exceptions(where, [&]() -> Result<std::unique_ptr<NashijiStage>> {
          if (file.empty()) return NashijiStage::make(pool, settings, stereo);
          auto exhibit = read_nashiji_exhibit(file);
          if (!exhibit) return exhibit.error();
          return NashijiStage::make(pool, settings, stereo, std::move(exhibit->scene), exhibit->home_yaw_deg,
                                    exhibit->exhibit.kiosk.frame_size);
        });
    if (!stage) return stage.error();
    return std::unique_ptr<Stage>(std::move(*stage));
  };
  source.broken = {settings.nashiji_frame_size, "urushi: nashiji", true, false};
  return source;
}

}  // namespace urushi::kiosk
