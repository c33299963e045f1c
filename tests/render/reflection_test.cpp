// The kiosk's planar reflections (core/render/planar_reflection.h) on the built-in exhibit, whose tray is a
// mirror: the reflection's matrices; the tray's floor brighter in front of the box and the cup with reflections
// on, and not one pixel changed outside the floor; and the same bits at any thread count and on every
// instruction set, at 1 and 4 samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>

#include "core/base/simd_targets.h"
#include "core/base/thread_pool.h"
#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"
#include "core/raster/framebuffer.h"
#include "core/raster/rasterizer.h"
#include "core/raytrace/makie_tracer.h"
#include "core/render/exhibit_scene.h"
#include "core/render/planar_reflection.h"

namespace urushi {
namespace {

constexpr int kWidth = 320, kHeight = 180;

TEST(PlanarReflection, TheMatrixMirrorsAcrossThePlaneAndIsItsOwnInverse) {
  const glm::vec4 plane = plane_of(glm::normalize(glm::vec3(0.2f, 1.0f, -0.1f)), 0.05f);
  const glm::mat4 r = reflection_matrix(plane);
  EXPECT_NEAR(glm::determinant(r), -1.0f, 1e-5f);
  const glm::mat4 twice = r * r;
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) EXPECT_NEAR(twice[c][row], c == row ? 1.0f : 0.0f, 1e-5f);
  const glm::vec3 n(plane);
  const glm::vec3 on = 0.05f * n + glm::vec3(0.3f, 0.0f, 0.0f) - glm::dot(glm::vec3(0.3f, 0, 0), n) * n;
  EXPECT_NEAR(glm::dot(plane, glm::vec4(on, 1.0f)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(glm::vec3(r * glm::vec4(on, 1.0f)) - on), 0.0f, 1e-6f);
  const glm::vec3 above = on + 0.02f * n;
  EXPECT_NEAR(glm::dot(plane, r * glm::vec4(above, 1.0f)), -0.02f, 1e-6f);
}

TEST(PlanarReflection, APlaneFollowsItsTransformAndTheClipKeepsWhatIsBeneath) {
  const glm::vec4 plane = plane_of({0, 1, 0}, 0.005f);
  const glm::mat4 view = glm::lookAt(glm::vec3(0.1f, 0.3f, 0.6f), glm::vec3(0, 0.045f, 0), glm::vec3(0, 1, 0));
  const glm::vec4 eye_plane = transform_plane(view, plane);
  const glm::vec4 room_point(0.03f, 0.005f, -0.02f, 1.0f);
  EXPECT_NEAR(glm::dot(eye_plane, view * room_point), 0.0f, 1e-6f);
  const auto mirror = mirror_view(view, plane, 1e-4f);
  ASSERT_TRUE(mirror.has_value());
  const glm::vec4 above = view * glm::vec4(0.03f, 0.05f, -0.02f, 1.0f);
  EXPECT_GT(glm::dot(mirror->clip, mirror->reflect * above), 0.0f) << "a piece's mirror image is kept";
  EXPECT_LT(glm::dot(mirror->clip, mirror->reflect * view * glm::vec4(0.03f, -0.01f, 0.0f, 1.0f)), 0.0f)
      << "the underside's is not";
  EXPECT_LT(glm::dot(mirror->clip, mirror->reflect * view * room_point), 0.0f) << "nor the face's itself";
  const glm::mat4 below = glm::lookAt(glm::vec3(0.1f, -0.3f, 0.6f), glm::vec3(0, 0.045f, 0), glm::vec3(0, 1, 0));
  EXPECT_FALSE(mirror_view(below, plane, 1e-4f).has_value()) << "from beneath the face there is nothing to see";
}

// The built-in exhibit at home, its four lights.
struct Frames {
  ImageRgba8 picture{kWidth, kHeight};
  ImageRgba8 floor{kWidth, kHeight};  // the tray's floor, drawn alone in white (hidden parts too)
};

Frames frame(int samples, unsigned threads, bool reflections) {
  ThreadPool pool(threads);
  auto loaded = load_exhibit(builtin_exhibit());
  EXPECT_TRUE(loaded.ok());
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  EXPECT_TRUE(scene.ok());
  const Pose pose = (*scene)->interaction_settings().home;
  const SceneView view = (*scene)->view(pose, kWidth, kHeight);
  RenderLook look = (*scene)->look();
  look.quality.samples = samples;
  look.quality.reflections = reflections;
  ExhibitRenderer renderer(pool);
  Frames out;
  const std::vector<RenderPiece> pieces = (*scene)->pieces(pose);
  renderer.render(pieces, (*scene)->lights(pose, view), view.view, view.projection, look, kWidth, kHeight, out.picture);
  EXPECT_TRUE(pieces[0].mirror_face != nullptr);
  EXPECT_GT(pieces[0].mirror_face->triangles.size(), 100u);
  Framebuffer floor(kWidth, kHeight);
  Rasterizer rasterizer(pool);
  rasterizer.clear(floor, {0, 0, 0, 1});
  DrawState state;
  state.projection = view.projection;
  state.model_view = view.view * pieces[0].model;
  rasterizer.draw(*pieces[0].mirror_face, state, floor);
  out.floor = floor.to_image();
  return out;
}

int brightness(const Rgba8& p) {
  return p.r + p.g + p.b;
}

class KioskReflections : public ::testing::TestWithParam<int> {};

TEST_P(KioskReflections, TheFloorMirrorsThePiecesAndNothingElseChanges) {
  const Frames off = frame(GetParam(), 2, false), on = frame(GetParam(), 2, true);
  long changed = 0, brighter = 0, darker = 0, outside = 0, floor_pixels = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      // A pixel is off the floor when neither it nor a neighbour is on it (a silhouette pixel of the floor's
      // edge at 4 samples is partly floor).
      bool near_floor = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int u = std::clamp(x + dx, 0, kWidth - 1), v = std::clamp(y + dy, 0, kHeight - 1);
          near_floor |= on.floor.row(v)[static_cast<std::size_t>(u)].r > 0;
        }
      floor_pixels += on.floor.row(y)[static_cast<std::size_t>(x)].r > 0;
      const Rgba8 a = off.picture.row(y)[static_cast<std::size_t>(x)],
                  b = on.picture.row(y)[static_cast<std::size_t>(x)];
      const bool differs = a.r != b.r || a.g != b.g || a.b != b.b;
      changed += differs;
      outside += differs && !near_floor;
      darker += b.r < a.r || b.g < a.g || b.b < a.b;
      brighter += brightness(b) >= brightness(a) + 6;
    }
  EXPECT_GT(floor_pixels, kWidth * kHeight / 10);
  EXPECT_EQ(outside, 0) << "only the tray's floor mirrors";
  EXPECT_EQ(darker, 0) << "a reflection only adds light";
  EXPECT_GT(brighter, floor_pixels / 40) << "the box's and the cup's mirror images on the floor";
  EXPECT_GT(changed, brighter);
}

TEST_P(KioskReflections, SameBitsAtAnyThreadCountAndOnEveryTarget) {
  const ImageRgba8 one = frame(GetParam(), 1, true).picture;
  auto same = [&](const ImageRgba8& other) {
    return std::memcmp(one.pixels().data(), other.pixels().data(), one.pixels().size_bytes()) == 0;
  };
  EXPECT_TRUE(same(frame(GetParam(), 2, true).picture));
  EXPECT_TRUE(same(frame(GetParam(), 3, true).picture));
  for (const std::int64_t target : simd::available_targets()) {
    simd::force_target(target);
    const ImageRgba8 on_target = frame(GetParam(), 2, true).picture;
    simd::force_target(0);
    EXPECT_TRUE(same(on_target)) << simd::target_name(target);
  }
}

// The truth's side (core/raytrace, TraceOptions::coat_mirror): the exhibit's mirror piece (the tray) is marked
// for the tracer and mirrors the others; with every coat mirroring, more of the picture changes.
TEST(TracedReflections, OnlyTheMirrorPiecesMirrorUnlessEveryCoatDoes) {
  ThreadPool pool(2);
  auto loaded = load_exhibit(builtin_exhibit());
  ASSERT_TRUE(loaded.ok());
  auto scene = ExhibitScene::make(std::move(*loaded), pool);
  ASSERT_TRUE(scene.ok());
  const Pose pose = (*scene)->interaction_settings().home;
  constexpr int w = 160, h = 90;
  const SceneView view = (*scene)->view(pose, w, h);
  const MakieScene traced = (*scene)->trace_scene(pose, view);
  ASSERT_TRUE(traced.pieces[0].mirror);
  ASSERT_FALSE(traced.pieces[1].mirror);
  auto tracer = MakieTracer::make(traced, pool);
  ASSERT_TRUE(tracer.ok());
  auto render = [&](TraceOptions::CoatMirror mirror) {
    TraceOptions o;
    o.spp = 4;
    o.coat_mirror = mirror;
    return (*tracer)->render(view.view, view.projection, w, h, o, pool);
  };
  const ImageRgbaF none = render(TraceOptions::CoatMirror::kNone);
  const ImageRgbaF tray = render(TraceOptions::CoatMirror::kMirrorPieces);
  const ImageRgbaF every = render(TraceOptions::CoatMirror::kEveryPiece);
  long tray_changed = 0, every_changed = 0;
  for (std::size_t i = 0; i < none.size(); ++i) {
    tray_changed += std::abs(tray.pixels()[i].r - none.pixels()[i].r) > 1e-4f;
    every_changed += std::abs(every.pixels()[i].r - none.pixels()[i].r) > 1e-4f;
  }
  EXPECT_GT(tray_changed, static_cast<long>(none.size() / 50)) << "the tray's floor mirrors the box and the cup";
  EXPECT_GT(every_changed, tray_changed) << "the box's and the cup's coats mirror the tray";
}

INSTANTIATE_TEST_SUITE_P(Samples, KioskReflections, ::testing::Values(1, 4));

}  // namespace
}  // namespace urushi
