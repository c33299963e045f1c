// GL_CLIP_PLANE0 (docs/fixed_function.md §20): geometry is cut where the eye-space plane's value turns
// negative, through the same clipper as the view volume's planes.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "core/raster/rasterizer.h"

namespace urushi {
namespace {

Framebuffer draw_screen_quad(const DrawState& state, int w, int h) {
  VertexArrays arrays;
  const std::vector<glm::vec3> positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  const std::vector<glm::uvec3> triangles = {{0, 1, 2}, {0, 2, 3}};
  arrays.positions = positions;
  arrays.triangles = triangles;
  ThreadPool pool(1);
  Rasterizer rasterizer(pool);
  Framebuffer fb(w, h);
  rasterizer.clear(fb, {0, 0, 0, 0});
  rasterizer.draw(arrays, state, fb);
  return fb;
}

TEST(ClipPlane, KeepsThePositiveSideOnly) {
  DrawState s;  // identity matrices: eye = clip = NDC
  s.clip_plane_enabled = true;
  s.clip_plane = {1, 0, 0, 0};  // x ≥ 0: the right half
  const Framebuffer fb = draw_screen_quad(s, 16, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) EXPECT_EQ(fb.colour8_row(y)[x] != 0, x >= 8) << x << "," << y;
}

TEST(ClipPlane, IsInEyeSpaceWhateverTheProjection) {
  DrawState s;
  s.projection = glm::ortho(-2.0f, 2.0f, -1.0f, 1.0f, -1.0f, 1.0f);  // eye x in [−2, 2] fills the picture
  s.model_view = glm::scale(glm::mat4(1.0f), glm::vec3(2.0f, 1.0f, 1.0f));
  s.clip_plane_enabled = true;
  s.clip_plane = {-1, 0, 0, -1};  // x_eye ≤ −1: the left quarter
  const Framebuffer fb = draw_screen_quad(s, 16, 4);
  for (int x = 0; x < 16; ++x) EXPECT_EQ(fb.colour8_row(1)[x] != 0, x < 4) << x;
}

TEST(ClipPlane, OffDrawsEverything) {
  DrawState s;
  s.clip_plane = {1, 0, 0, 0};  // set but not enabled
  const Framebuffer fb = draw_screen_quad(s, 16, 8);
  for (int x = 0; x < 16; ++x) EXPECT_NE(fb.colour8_row(3)[x], 0u) << x;
}

}  // namespace
}  // namespace urushi
