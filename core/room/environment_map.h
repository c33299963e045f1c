// The room's light (issue 21, item 5): an environment held as an equirectangular picture of radiance around the
// piece — latitude–longitude, 2:1, +y up, row 0 the zenith, the picture's centre column the room's −z (what a
// viewer at home, on +z, sees behind the pieces) — turned about +y and scaled by an intensity. The map is
// piecewise constant, one radiance per texel, so that what it returns, what it samples and the density it
// samples with agree exactly: the ray tracer's importance sampling (core/raytrace) is unbiased against the very
// function the kiosk's lights are cut from (median_cut.h).
//
// Sampling is by luminance × sin θ, the share of the sphere's power a texel holds: a marginal over rows, then a
// conditional within the row, each a cumulative table searched by bisection.
#pragma once

#include <filesystem>
#include <glm/glm.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/result.h"
#include "core/image/image.h"

namespace urushi {

// An environment file holds at most this many pixels (a 4096×2048 panorama): with its sampling tables it costs
// 160 MB, and a sphere map of 256² cannot show finer detail than a 1024×512 one.
inline constexpr std::int64_t kEnvironmentPixelBudget = std::int64_t{4096} * 2048;

class EnvironmentMap {
 public:
  // `picture` is valid radiance (check_environment_picture); rotation in degrees about +y, intensity > 0.
  EnvironmentMap(ImageRgbaF picture, float rotation_deg, float intensity);

  // Radiance arriving from room direction `towards` (unit length), intensity included.
  glm::vec3 radiance(const glm::vec3& towards) const;

  struct Sample {
    glm::vec3 direction{0.0f, 1.0f, 0.0f};  // room space, unit length, towards the light
    glm::vec3 radiance{0.0f};
    float pdf = 0.0f;  // per steradian
  };
  // u in [0, 1)²; the texel is chosen by its power, the point uniformly in it (in u and v).
  Sample sample(glm::vec2 u) const;
  float pdf(const glm::vec3& towards) const;

  // Σ L cos θ dω over the hemisphere about `normal`: the irradiance of a surface facing there, unshadowed.
  glm::vec3 irradiance(const glm::vec3& normal) const;

  const ImageRgbaF& picture() const { return picture_; }
  float rotation_deg() const { return rotation_deg_; }
  float intensity() const { return intensity_; }
  // Room direction ↔ the picture's own (unrotated) frame.
  glm::vec3 to_room(const glm::vec3& local) const;
  glm::vec3 to_local(const glm::vec3& room) const;

  // The direction of picture coordinates (u, v) ∈ [0, 1]², in the picture's own frame, and back.
  static glm::vec3 direction_of(float u, float v);
  static glm::vec2 coordinates_of(const glm::vec3& local);

 private:
  ImageRgbaF picture_;
  float rotation_deg_ = 0.0f, intensity_ = 1.0f;
  float cos_r_ = 1.0f, sin_r_ = 0.0f;
  std::vector<float> row_cdf_;    // height + 1 entries, 0 … 1
  std::vector<float> texel_cdf_;  // per row, width + 1 entries, 0 … 1
  std::vector<float> row_power_;  // per row: its share of the whole
  double total_power_ = 0.0;      // Σ luminance · sin θ over texels
};

// Errors "<file>: <problem>" for what a user's file can hold that a map cannot be: not 2:1, smaller than 16×8,
// a NaN, an infinity or a negative radiance (placed at its pixel), or no light at all.
Status check_environment_picture(const ImageRgbaF& picture, const std::string& file);

// The two environments the project makes itself, by name (builtin_rooms.h).
bool is_builtin_environment(std::string_view name);
const std::vector<std::string>& builtin_environment_names();

// An environment by exhibit name: a built-in ("gallery", "studio") or an OpenEXR file, read within
// kEnvironmentPixelBudget and checked. `where` prefixes errors about the setting itself.
Result<EnvironmentMap> load_environment(const std::filesystem::path& file, float rotation_deg, float intensity);

}  // namespace urushi
