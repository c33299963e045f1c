// The light limit (kMaxNashijiLights, nashiji_tracer.h): a curved piece keeps a point's lights in arrays of that
// length, so every way of giving a tracer lights — the panel's make and make_with_flakes, the curved pieces'
// make, set_lights — refuses more with one line naming the limit, and a refused set_lights leaves the tracer's
// pictures as they were.
#include <gtest/gtest.h>

#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <vector>

#include "core/nashiji/builtin_nashiji.h"

namespace urushi {
namespace {

const std::string kTooMany = "nashiji: 17 lights, at most 16";

std::vector<TraceLight> lights(std::size_t count) {
  TraceLight light;
  light.direction = glm::normalize(glm::vec3(0.3f, 1.0f, 0.4f));
  light.irradiance = Rgb(0.5f);
  return std::vector<TraceLight>(count, light);
}

NashijiScene natsume() {
  auto scene = builtin_nashiji_piece("natsume");
  EXPECT_TRUE(scene.ok());
  return std::move(scene).value();
}

ImageRgbaF small_picture(const NashijiTracer& tracer, const NashijiScene& scene, ThreadPool& pool) {
  const glm::mat4 view = nashiji_view(scene, 0.0f, scene.pitch_deg, scene.distance);
  const glm::mat4 projection = glm::perspective(glm::radians(scene.fov_deg), 4.0f / 3.0f, 0.05f, 2.0f);
  return tracer.render(view, projection, 32, 24, pool);
}

bool same_bits(const ImageRgbaF& a, const ImageRgbaF& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (std::memcmp(&a.at(x, y), &b.at(x, y), sizeof(RgbaF)) != 0) return false;
  return true;
}

TEST(NashijiLights, ThePanelTakesUpToTheLimitAndNoMore) {
  ThreadPool pool(2);
  const NashijiPanel panel;
  auto refused = NashijiTracer::make(panel, lights(kMaxNashijiLights + 1), {}, pool);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().message, kTooMany);
  auto by_hand = NashijiTracer::make_with_flakes(panel, {}, lights(kMaxNashijiLights + 1), {});
  ASSERT_FALSE(by_hand.ok());
  EXPECT_EQ(by_hand.error().message, kTooMany);
  EXPECT_TRUE(NashijiTracer::make_with_flakes(panel, {}, lights(kMaxNashijiLights), {}).ok());
}

TEST(NashijiLights, CurvedPiecesTakeUpToTheLimitAndNoMore) {
  ThreadPool pool(2);
  const NashijiScene scene = natsume();
  auto refused = NashijiTracer::make(scene.surfaces, lights(kMaxNashijiLights + 1), {}, pool);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().message, kTooMany);
}

// For both kinds of tracer: set_lights refuses one light too many and keeps the lights it had, bit for bit;
// the limit itself is taken.
TEST(NashijiLights, SetLightsRefusesMoreThanTheLimitAndKeepsItsLights) {
  ThreadPool pool(2);
  for (const NashijiScene& scene : {builtin_nashiji_scene(), natsume()}) {
    auto tracer = make_nashiji_tracer(scene, {}, pool);
    ASSERT_TRUE(tracer.ok()) << tracer.error().message;
    const ImageRgbaF before = small_picture(**tracer, scene, pool);
    const Status refused = (*tracer)->set_lights(lights(kMaxNashijiLights + 1));
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().message, kTooMany);
    EXPECT_TRUE(same_bits(small_picture(**tracer, scene, pool), before));
    EXPECT_TRUE((*tracer)->set_lights(lights(kMaxNashijiLights)).ok());
    EXPECT_FALSE(same_bits(small_picture(**tracer, scene, pool), before));
  }
}

}  // namespace
}  // namespace urushi
