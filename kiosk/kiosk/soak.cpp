#include "kiosk/kiosk/soak.h"

#include <cstdio>
#include <exception>

#include "core/interaction/interaction.h"
#include "core/interaction/recording.h"
#include "core/render/exhibit_renderer.h"

namespace urushi::kiosk {
namespace {

// Resident memory in MB (Linux: /proc/self/statm's second field, in pages).
double resident_mb() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0.0;
  long pages = 0, resident = 0;
  const int read = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  return read == 2 ? static_cast<double>(resident) * 4096.0 / (1024.0 * 1024.0) : 0.0;
}

}  // namespace

int soak(const KioskOptions& o, const KioskSettings& k, ExhibitScene& scene, ThreadPool& pool,
         std::vector<InputEvent> visitor) {
  const glm::ivec2 size = o.size.value_or(k.soak_frame_size);
  InteractionSettings settings = scene.interaction_settings();
  if (!check_settings(settings)) settings = InteractionSettings{};  // as the exhibit stage does
  settings.zoom_buttons = zoom_buttons(size, k.zoom_buttons);
  Interaction interaction(settings, 0.0);
  ExhibitRenderer renderer(pool, k.sphere_map_size, scene.coat());
  ReplaySource replay(visitor, 0.0);
  ImageRgba8 image;
  double start_mb = 0;
  int cycles = 0, errors = 0;
  for (int frame = 0; frame < o.soak; ++frame) {
    const double now = frame * k.soak_step_s;
    if (replay.finished() && interaction.state() == InteractionState::kAttract)
      replay.restart(now + k.soak_visitor_pause_s);
    const InteractionFrame& state = interaction.update(now, replay.take_until(now));
    for (const StateChange& c : state.changes) cycles += c.to == InteractionState::kAttract;
    try {
      const SceneView v = scene.view(state.pose, size.x, size.y);
      renderer.render(scene.pieces(state.pose), scene.lights(state.pose, v), v.view, v.projection,
                      scene.look(state.pose, v), size.x, size.y, image);
    } catch (const std::exception& e) {
      ++errors;
      std::fprintf(stderr, "urushi-kiosk: soak frame %d: %s\n", frame, e.what());
    }
    if (frame == k.soak_baseline_frame) start_mb = resident_mb();  // the first frames allocate what they keep
  }
  std::printf(
      "soak: %d frames of %dx%d, %d returns to attract, %d errors, resident memory %.1f MB after %d "
      "frames, %.1f MB at the end\n",
      o.soak, size.x, size.y, cycles, errors, start_mb, k.soak_baseline_frame, resident_mb());
  return errors == 0 ? 0 : 1;
}

}  // namespace urushi::kiosk
