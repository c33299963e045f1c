// The shadow maps' own rules (core/render/shadow_pass.h): drawing only the front faces of the closed pieces leaves
// the built-in exhibit's maps as drawing every face made them (the nearest surface along a ray into a closed,
// consistently wound mesh is a face turned towards the light), from each of its four lights and turned: but for a
// few texels of 512² on silhouettes seen edge-on, where a back face's depth at the texel's centre was nearer, by
// far less than the comparison's bias (kShadowBiasTexels texels' depth).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/base/thread_pool.h"
#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"
#include "core/raster/rasterizer.h"
#include "core/render/exhibit_scene.h"
#include "core/render/shadow_pass.h"

namespace urushi {
namespace {

// Texels whose depths differ, and by how much at most.
struct Difference {
  int texels = 0;
  float most = 0.0f;
};

Difference compare(const Framebuffer& a, const Framebuffer& b) {
  Difference d;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const float delta = std::abs(a.depth_row(y)[x] - b.depth_row(y)[x]);
      if (delta != 0.0f) ++d.texels, d.most = std::max(d.most, delta);
    }
  return d;
}

TEST(ShadowMaps, FrontFacesOfClosedPiecesAloneMakeTheSameMap) {
  ThreadPool pool(2);
  auto loaded = load_exhibit(builtin_exhibit());
  ASSERT_TRUE(loaded.ok());
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  ASSERT_TRUE(scene.ok());
  Rasterizer rasterizer(pool);
  int closed_pieces = 0;
  for (const double yaw : {0.0, 37.0}) {
    Pose pose = (*scene)->interaction_settings().home;
    pose.yaw = yaw;
    const SceneView view = (*scene)->view(pose, 320, 180);
    const std::vector<RenderPiece> pieces = (*scene)->pieces(pose);
    std::vector<RenderPiece> open = pieces;
    for (RenderPiece& piece : open) {
      closed_pieces += piece.closed;
      piece.closed = false;
    }
    for (const SphereLight& light : (*scene)->lights(pose, view)) {
      const glm::vec3 towards = glm::normalize(light.direction);
      KeyShadow culled, every_face;
      render_key_shadow(rasterizer, pieces, view.view, towards, 512, culled);
      render_key_shadow(rasterizer, open, view.view, towards, 512, every_face);
      ASSERT_EQ(culled.depth.width(), every_face.depth.width());
      const Difference d = compare(culled.depth, every_face.depth);
      EXPECT_LE(d.texels, 4) << yaw;
      EXPECT_LT(d.most, 1e-3f) << yaw;
      EXPECT_EQ(std::memcmp(culled.eye_planes.data(), every_face.eye_planes.data(), sizeof culled.eye_planes), 0);
    }
  }
  EXPECT_GT(closed_pieces, 0) << "the built-in exhibit has closed pieces, or this test tests nothing";
}

}  // namespace
}  // namespace urushi
