#include "core/room/environment_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/image/exr.h"
#include "core/room/builtin_rooms.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float luminance(const RgbaF& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// The first index i with cdf[i + 1] > x, for a cumulative table of n + 1 entries from 0 to 1.
int find_interval(const float* cdf, int n, float x) {
  const float* it = std::upper_bound(cdf + 1, cdf + n + 1, x);
  return std::clamp(static_cast<int>(it - cdf) - 1, 0, n - 1);
}

}  // namespace

glm::vec3 EnvironmentMap::direction_of(float u, float v) {
  const float phi = 2.0f * kPi * (u - 0.5f), theta = kPi * v;
  const float s = std::sin(theta);
  return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

glm::vec2 EnvironmentMap::coordinates_of(const glm::vec3& d) {
  const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
  const float phi = std::atan2(d.x, -d.z);
  return {phi / (2.0f * kPi) + 0.5f, theta / kPi};
}

EnvironmentMap::EnvironmentMap(ImageRgbaF picture, float rotation_deg, float intensity)
    : picture_(std::move(picture)), rotation_deg_(rotation_deg), intensity_(intensity) {
  const float r = rotation_deg * (kPi / 180.0f);
  cos_r_ = std::cos(r);
  sin_r_ = std::sin(r);
  const int w = picture_.width(), h = picture_.height();
  row_cdf_.assign(static_cast<std::size_t>(h) + 1, 0.0f);
  texel_cdf_.assign(static_cast<std::size_t>(h) * (static_cast<std::size_t>(w) + 1), 0.0f);
  row_power_.assign(static_cast<std::size_t>(h), 0.0f);
  std::vector<double> rows(static_cast<std::size_t>(h), 0.0);
  for (int y = 0; y < h; ++y) {
    const double sin_theta = std::sin(kPi * (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
    float* cdf = &texel_cdf_[static_cast<std::size_t>(y) * (static_cast<std::size_t>(w) + 1)];
    double sum = 0.0;
    for (int x = 0; x < w; ++x) {
      sum += static_cast<double>(luminance(picture_.at(x, y))) * sin_theta;
      cdf[x + 1] = static_cast<float>(sum);
    }
    for (int x = 1; x <= w; ++x) cdf[x] = sum > 0.0 ? static_cast<float>(cdf[x] / sum) : static_cast<float>(x) / w;
    cdf[w] = 1.0f;
    rows[static_cast<std::size_t>(y)] = sum;
    total_power_ += sum;
  }
  double running = 0.0;
  for (int y = 0; y < h; ++y) {
    running += rows[static_cast<std::size_t>(y)];
    row_cdf_[static_cast<std::size_t>(y) + 1] = total_power_ > 0.0 ? static_cast<float>(running / total_power_) : 1.0f;
    row_power_[static_cast<std::size_t>(y)] =
        total_power_ > 0.0 ? static_cast<float>(rows[static_cast<std::size_t>(y)] / total_power_) : 0.0f;
  }
  row_cdf_[static_cast<std::size_t>(h)] = 1.0f;
}

glm::vec3 EnvironmentMap::to_room(const glm::vec3& l) const {
  return {cos_r_ * l.x + sin_r_ * l.z, l.y, -sin_r_ * l.x + cos_r_ * l.z};
}

glm::vec3 EnvironmentMap::to_local(const glm::vec3& d) const {
  return {cos_r_ * d.x - sin_r_ * d.z, d.y, sin_r_ * d.x + cos_r_ * d.z};
}

glm::vec3 EnvironmentMap::radiance(const glm::vec3& towards) const {
  const glm::vec2 uv = coordinates_of(to_local(towards));
  const int w = picture_.width(), h = picture_.height();
  const int x = std::clamp(static_cast<int>(uv.x * static_cast<float>(w)), 0, w - 1);
  const int y = std::clamp(static_cast<int>(uv.y * static_cast<float>(h)), 0, h - 1);
  const RgbaF& c = picture_.at(x, y);
  return glm::vec3(c.r, c.g, c.b) * intensity_;
}

EnvironmentMap::Sample EnvironmentMap::sample(glm::vec2 u) const {
  Sample s;
  if (!(total_power_ > 0.0)) return s;
  const int w = picture_.width(), h = picture_.height();
  const int y = find_interval(row_cdf_.data(), h, u.y);
  const float* cdf = &texel_cdf_[static_cast<std::size_t>(y) * (static_cast<std::size_t>(w) + 1)];
  const int x = find_interval(cdf, w, u.x);
  // Where in the texel: the remainder of each coordinate's search, rescaled, keeps the samples stratified.
  const float row_width = row_cdf_[static_cast<std::size_t>(y) + 1] - row_cdf_[static_cast<std::size_t>(y)];
  const float fy = row_width > 0.0f ? (u.y - row_cdf_[static_cast<std::size_t>(y)]) / row_width : 0.5f;
  const float texel_width = cdf[x + 1] - cdf[x];
  const float fx = texel_width > 0.0f ? (u.x - cdf[x]) / texel_width : 0.5f;
  const float pu = (static_cast<float>(x) + std::clamp(fx, 0.0f, 0.999f)) / static_cast<float>(w);
  const float pv = (static_cast<float>(y) + std::clamp(fy, 0.001f, 0.999f)) / static_cast<float>(h);
  s.direction = to_room(direction_of(pu, pv));
  // The texel found again from the direction, so that a sample's radiance and density are exactly what
  // radiance() and pdf() give for it (the round trip through the direction can land on a texel's neighbour).
  s.radiance = radiance(s.direction);
  s.pdf = pdf(s.direction);
  return s;
}

float EnvironmentMap::pdf(const glm::vec3& towards) const {
  if (!(total_power_ > 0.0)) return 0.0f;
  const glm::vec2 uv = coordinates_of(to_local(towards));
  const int w = picture_.width(), h = picture_.height();
  const int x = std::clamp(static_cast<int>(uv.x * static_cast<float>(w)), 0, w - 1);
  const int y = std::clamp(static_cast<int>(uv.y * static_cast<float>(h)), 0, h - 1);
  const float* cdf = &texel_cdf_[static_cast<std::size_t>(y) * (static_cast<std::size_t>(w) + 1)];
  const float p_texel = row_power_[static_cast<std::size_t>(y)] * (cdf[x + 1] - cdf[x]);
  const float sin_theta = std::sin(kPi * uv.y);
  return sin_theta > 0.0f ? p_texel * static_cast<float>(w) * static_cast<float>(h) / (2.0f * kPi * kPi * sin_theta)
                          : 0.0f;
}

glm::vec3 EnvironmentMap::irradiance(const glm::vec3& normal) const {
  const int w = picture_.width(), h = picture_.height();
  glm::dvec3 sum(0.0);
  for (int y = 0; y < h; ++y) {
    const float v0 = static_cast<float>(y) / static_cast<float>(h),
                v1 = static_cast<float>(y + 1) / static_cast<float>(h);
    const double solid_angle = 2.0 * kPi / w * (std::cos(kPi * v0) - std::cos(kPi * v1));
    for (int x = 0; x < w; ++x) {
      const glm::vec3 d = to_room(direction_of((static_cast<float>(x) + 0.5f) / static_cast<float>(w),
                                               (static_cast<float>(y) + 0.5f) / static_cast<float>(h)));
      const float c = glm::dot(d, normal);
      if (c <= 0.0f) continue;
      const RgbaF& p = picture_.at(x, y);
      sum += glm::dvec3(p.r, p.g, p.b) * (static_cast<double>(c) * solid_angle);
    }
  }
  return glm::vec3(sum) * intensity_;
}

Status check_environment_picture(const ImageRgbaF& picture, const std::string& file) {
  const int w = picture.width(), h = picture.height();
  if (w != 2 * h)
    return error_at(file, "an environment must be 2:1 (latitude-longitude), this is " + std::to_string(w) + "x" +
                              std::to_string(h));
  if (h < 8)
    return error_at(
        file, "an environment must be at least 16x8 pixels, this is " + std::to_string(w) + "x" + std::to_string(h));
  bool any_light = false;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const RgbaF& p = picture.at(x, y);
      const std::string at = " at pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
      if (!std::isfinite(p.r) || !std::isfinite(p.g) || !std::isfinite(p.b))
        return error_at(file, "radiance is not a finite number" + at + " (NaN or infinity)");
      if (p.r < 0.0f || p.g < 0.0f || p.b < 0.0f) return error_at(file, "negative radiance" + at);
      any_light = any_light || p.r + p.g + p.b > 0.0f;
    }
  if (!any_light) return error_at(file, "the environment is black everywhere: it gives no light");
  return {};
}

bool is_builtin_environment(std::string_view name) {
  const auto& names = builtin_environment_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

const std::vector<std::string>& builtin_environment_names() {
  static const std::vector<std::string> names = {"gallery", "studio"};
  return names;
}

Result<EnvironmentMap> load_environment(const std::filesystem::path& file, float rotation_deg, float intensity) {
  if (is_builtin_environment(file.string()))
    return EnvironmentMap(make_builtin_room(file.string()), rotation_deg, intensity);
  auto picture = read_exr(file, kEnvironmentPixelBudget);
  if (!picture) return picture.error();
  if (Status s = check_environment_picture(*picture, file.string()); !s) return s.error();
  return EnvironmentMap(std::move(*picture), rotation_deg, intensity);
}

}  // namespace urushi
