#include "core/raster/camera.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>

namespace urushi {

glm::mat4 model_view_matrix(const ViewSpec& view) {
  glm::mat4 m = glm::lookAt(view.eye, view.target, view.up);
  m = glm::rotate(m, glm::radians(view.pitch_degrees), glm::vec3(1, 0, 0));
  return glm::rotate(m, glm::radians(view.yaw_degrees), glm::vec3(0, 1, 0));
}

glm::mat4 projection_matrix(const ViewSpec& view, int width, int height) {
  return glm::perspective(glm::radians(view.fov_y_degrees), static_cast<float>(width) / static_cast<float>(height),
                          view.near, view.far);
}

void fit_depth_range(ViewSpec& view, glm::vec3 centre, float radius) {
  float distance = glm::length(view.eye - centre);
  view.far = distance + radius * 1.05f + 1e-3f;
  view.near = std::max(view.far / 1000.0f, (distance - radius * 1.05f) * 0.95f);
}

}  // namespace urushi
