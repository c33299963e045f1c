// The room's light (core/room): the map samples by its own density (checked statistically against the
// irradiance it integrates, fixed seeds), the median cut keeps the map's power, the built-in rooms are what
// their header says, and every bad environment file is one line naming the file and the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/base/hash.h"
#include "core/room/builtin_rooms.h"
#include "core/room/environment_map.h"
#include "core/room/median_cut.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;
const fs::path kHostile = fs::path(URUSHI_FIXTURES) / "hostile";

float luminance(const glm::vec3& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

glm::vec2 random2(std::uint32_t i) {
  return {static_cast<float>(hash2(i, 1u) >> 8) * 0x1p-24f, static_cast<float>(hash2(i, 2u) >> 8) * 0x1p-24f};
}

TEST(EnvironmentMap, ImportanceSamplingIntegratesTheIrradianceItComputes) {
  const EnvironmentMap map(make_builtin_room("gallery"), 30.0f, 2.0f);
  for (const glm::vec3 n : {glm::vec3(0, 1, 0), glm::normalize(glm::vec3(1, 0.2f, 0.3f)), glm::vec3(0, -1, 0)}) {
    glm::dvec3 sum(0.0);
    constexpr int kSamples = 200000;
    for (int i = 0; i < kSamples; ++i) {
      const EnvironmentMap::Sample s = map.sample(random2(static_cast<std::uint32_t>(i)));
      if (!(s.pdf > 0.0f)) continue;
      EXPECT_EQ(map.pdf(s.direction), s.pdf);
      const float c = glm::dot(s.direction, n);
      if (c > 0.0f) sum += glm::dvec3(s.radiance) * static_cast<double>(c / s.pdf);
    }
    const glm::vec3 estimate = glm::vec3(sum / static_cast<double>(kSamples)), exact = map.irradiance(n);
    EXPECT_NEAR(luminance(estimate), luminance(exact), 0.02f * luminance(exact)) << n.x << " " << n.y << " " << n.z;
  }
}

TEST(EnvironmentMap, RotationTurnsTheRoomAboutUp) {
  const ImageRgbaF picture = make_builtin_room("studio");
  const EnvironmentMap still(picture, 0.0f, 1.0f), turned(picture, 90.0f, 1.0f);
  for (const glm::vec3 d : {glm::normalize(glm::vec3(1, 0.3f, 0)), glm::normalize(glm::vec3(0.2f, 0.5f, -1))}) {
    EXPECT_EQ(turned.radiance(turned.to_room(d)), still.radiance(d));
    const glm::vec3 back = turned.to_local(turned.to_room(d));
    EXPECT_NEAR(glm::length(back - d), 0.0f, 1e-6f);
  }
  // +90° about +y takes −z (the picture's centre) to −x.
  EXPECT_NEAR(glm::length(turned.to_room({0, 0, -1}) - glm::vec3(-1, 0, 0)), 0.0f, 1e-6f);
}

TEST(MedianCut, TheLightsHoldTheMapsPowerAndItsIrradiance) {
  const EnvironmentMap map(make_builtin_room("gallery"), 0.0f, 1.0f);
  for (int count : {1, 4, 64}) {
    const std::vector<DistantLight> lights = median_cut(map, count);
    EXPECT_EQ(static_cast<int>(lights.size()), count);
    // The up-facing irradiance through the lights, against the map's: exact for one light per texel, and
    // closer the more regions (a region's light stands in for its whole spread of directions).
    glm::vec3 up(0.0f);
    for (const DistantLight& l : lights) up += l.irradiance * std::max(0.0f, l.direction.y);
    const float tolerance = count == 1 ? 1.0f : count == 4 ? 0.15f : 0.03f;
    EXPECT_NEAR(luminance(up), 1.0f, tolerance) << count;
  }
  glm::vec3 power(0.0f);
  for (const DistantLight& l : median_cut(map, 16)) power += l.irradiance;
  glm::vec3 whole(0.0f);
  for (const DistantLight& l : median_cut(map, 1)) whole += l.irradiance;
  EXPECT_NEAR(luminance(power), luminance(whole), 1e-4f * luminance(whole));
}

TEST(BuiltinRooms, AreSoftLightFromAboveScaledToOneOnAnUpFacingSurface) {
  for (const std::string& name : builtin_environment_names()) {
    const ImageRgbaF picture = make_builtin_room(name);
    EXPECT_EQ(picture.width(), 2 * picture.height());
    EXPECT_TRUE(check_environment_picture(picture, name).ok());
    const EnvironmentMap map(picture, 0.0f, 1.0f);
    EXPECT_NEAR(luminance(map.irradiance({0, 1, 0})), 1.0f, 1e-3f) << name;
    EXPECT_LT(luminance(map.irradiance({0, -1, 0})), 0.2f) << name << ": the floor is dark";
  }
  EXPECT_TRUE(is_builtin_environment("gallery"));
  EXPECT_FALSE(is_builtin_environment("gallery.exr"));
}

TEST(LoadEnvironment, EveryBadFileIsOneLineNamingItAndTheProblem) {
  struct Case {
    const char* file;
    const char* problem;
  };
  for (const Case& c :
       {Case{"env-nan.exr", "not a finite number at pixel (7, 3)"},
        Case{"env-infinity.exr", "not a finite number at pixel (20, 9)"}, Case{"env-square.exr", "must be 2:1"},
        Case{"env-truncated.exr", "truncated"}, Case{"no-such-environment.exr", "no such file"}}) {
    const fs::path file = kHostile / c.file;
    auto map = load_environment(file, 0.0f, 1.0f);
    ASSERT_FALSE(map.ok()) << c.file;
    const std::string& m = map.error().message;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_NE(m.find(file.string()), std::string::npos) << m;
    EXPECT_NE(m.find(c.problem), std::string::npos) << m;
  }
  ImageRgbaF black(32, 16, RgbaF{0, 0, 0, 1});
  EXPECT_NE(check_environment_picture(black, "b.exr").error().message.find("no light"), std::string::npos);
  ImageRgbaF negative(32, 16, RgbaF{1, 1, 1, 1});
  negative.at(3, 4).b = -1.0f;
  EXPECT_EQ(check_environment_picture(negative, "n.exr").error().message, "n.exr: negative radiance at pixel (3, 4)");
}

}  // namespace
}  // namespace urushi
