#include "core/exhibit/exhibit.h"

#include <glm/gtc/matrix_transform.hpp>

namespace urushi {

glm::mat4 placement_matrix(const Placement& p) {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), p.position);
  m = glm::rotate(m, glm::radians(p.rotation_deg.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(p.rotation_deg.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(p.rotation_deg.x), glm::vec3(1, 0, 0));
  return glm::scale(m, p.scale);
}

std::vector<ExhibitLight> default_lights() {
  ExhibitLight key;
  key.direction = {0.6f, 0.9f, 0.8f};
  key.colour = {1.0f, 0.92f, 0.8f};
  key.intensity = 2.5f;
  ExhibitLight fill;
  fill.direction = {-0.8f, 0.4f, 0.3f};
  fill.colour = {0.75f, 0.85f, 1.0f};
  fill.intensity = 0.6f;
  return {key, fill};
}

Quality quality_preset(QualityLevel level) {
  Quality q;
  q.level = level;
  switch (level) {
    case QualityLevel::kLow:  // the paper's one pass
      q.samples = 1;
      q.anisotropy = 1;
      q.shadows = false;
      q.coat_transmittance = false;
      q.reflections = false;
      break;
    case QualityLevel::kMedium:
      q.samples = 1;
      break;
    case QualityLevel::kHigh:
      break;
  }
  return q;
}

Quality at_level(const Quality& q, QualityLevel level) {
  Quality out = quality_preset(level);
  out.target_fps = q.target_fps;
  out.adaptive = q.adaptive;
  return out;
}

namespace {
constexpr const char* kLevelNames[] = {"low", "medium", "high"};
}

const char* quality_level_name(QualityLevel level) {
  return kLevelNames[static_cast<int>(level)];
}

std::optional<QualityLevel> quality_level_named(const std::string& name) {
  for (int i = 0; i < 3; ++i)
    if (name == kLevelNames[i]) return static_cast<QualityLevel>(i);
  return std::nullopt;
}

const std::vector<std::string>& exhibit_shape_names() {
  static const std::vector<std::string> names = {"bowl",    "box",  "box-body", "box-lid", "cup",
                                                 "natsume", "tray", "sphere",   "quad"};
  return names;
}

}  // namespace urushi
