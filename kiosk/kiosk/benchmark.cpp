#include "kiosk/kiosk/benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/render/exhibit_renderer.h"
#include "core/render/quality_governor.h"

namespace urushi::kiosk {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int benchmark(const KioskOptions& o, const KioskSettings& k, ExhibitScene& scene, ThreadPool& pool) {
  const glm::ivec2 size = o.size.value_or(scene.exhibit().kiosk.frame_size);
  const int frames = o.frames > 0 ? o.frames : k.benchmark_frames;
  ExhibitRenderer renderer(pool, k.sphere_map_size, scene.coat());
  ImageRgba8 image;
  Pose pose = scene.interaction_settings().home;
  for (int moving = 0; moving < 2; ++moving) {
    std::vector<double> ms, maps, raster, tone;
    for (int i = 0; i < frames + k.benchmark_warmup; ++i) {
      pose.yaw = k.benchmark_turn_deg_s * i / k.benchmark_fps;
      if (moving) pose.light_yaw = k.benchmark_light_swing_deg * std::sin(i * k.benchmark_light_rad_per_frame);
      const auto start = std::chrono::steady_clock::now();
      const SceneView v = scene.view(pose, size.x, size.y);
      const auto pieces = scene.pieces(pose);
      renderer.render(pieces, scene.lights(pose, v), v.view, v.projection, scene.look(pose, v), size.x, size.y, image);
      if (i >= k.benchmark_warmup) {
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        maps.push_back(renderer.last_times().sphere_maps_ms);
        raster.push_back(renderer.last_times().raster_ms);
        tone.push_back(renderer.last_times().tone_ms);
      }
    }
    std::printf(
        "%s: %dx%d, %d frames, median %.2f ms (%.1f fps), sphere maps %.2f ms, raster %.2f ms, tone %.2f ms, "
        "%u threads, %s\n",
        moving ? "light moving" : "lights still", size.x, size.y, frames, median(ms), 1000.0 / median(ms), median(maps),
        median(raster), median(tone), pool.size(), describe(scene.look().quality).c_str());
  }
  return 0;
}

}  // namespace urushi::kiosk
