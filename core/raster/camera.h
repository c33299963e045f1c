// The matrices a GL 1.x program builds with gluPerspective, gluLookAt and glRotate, so that urushi's tools and
// the llvmpipe reference scenes describe a view the same way:
//   model-view = lookAt(eye, target, up) · Rx(pitch) · Ry(yaw)
//   projection = perspective(fov_y, width / height, near, far)
#pragma once

#include <glm/glm.hpp>

namespace urushi {

struct ViewSpec {
  glm::vec3 eye{0.0f, 0.0f, 3.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y_degrees = 40.0f;
  float yaw_degrees = 0.0f;
  float pitch_degrees = 0.0f;
  float near = 0.0f;  // 0: fit to the scene's bounding sphere (see fit_depth_range)
  float far = 0.0f;
};

glm::mat4 model_view_matrix(const ViewSpec& view);
glm::mat4 projection_matrix(const ViewSpec& view, int width, int height);

// Near and far planes that hold a bounding sphere (centre, radius) seen from `eye`: far just beyond it, near
// just before it but never closer than far/1000 (the camera may be inside the sphere; then the near plane
// clips).
void fit_depth_range(ViewSpec& view, glm::vec3 centre, float radius);

}  // namespace urushi
