// Issue 8: nashiji over the curved pieces of an exhibit, through their UV charts (core/nashiji/surface_chart.h,
// the locally flat shell): the flakes follow the density per area of the real surface; a 4× zoom shows the same
// flakes in the same places; on a plane the curved path gives the flat panel's picture; the built-in natsume
// against its golden image; the nashiji exhibit example parses and renders; bad input is one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <map>

#include "core/exhibit/parse.h"
#include "core/geometry/shapes.h"
#include "core/image/colour.h"
#include "core/image/png.h"
#include "core/nashiji/builtin_nashiji.h"
#include "core/nashiji/exhibit_nashiji.h"
#include "core/nashiji/surface_chart.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

float luminance(const RgbaF& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

NashijiScene natsume() {
  auto scene = builtin_nashiji_piece("natsume");
  EXPECT_TRUE(scene.ok());
  return std::move(scene).value();
}

glm::mat4 projection_of(const NashijiScene& s, int w, int h) {
  return glm::perspective(glm::radians(s.fov_deg), float(w) / float(h), 0.05f, 2.0f);
}

// The picture as the golden image keeps it: linear radiance × 4 to sRGB 8-bit (no tone curve, so that the test
// needs nothing of core/render).
ImageRgba8 encoded(const ImageRgbaF& image) {
  ImageRgba8 out(image.width(), image.height());
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const RgbaF c = image.at(x, y);
      out.at(x, y) = {linear_to_srgb8(std::min(1.0f, 4.0f * c.r)), linear_to_srgb8(std::min(1.0f, 4.0f * c.g)),
                      linear_to_srgb8(std::min(1.0f, 4.0f * c.b)), 255};
    }
  return out;
}

// Density per area of the real surface: one layer of 4 flakes per mm² over the natsume, counted in bands of
// the profile (whole rings of triangles, so that each triangle's real area falls in one band), against
// 4e6 × the band's surface area: χ² with one degree of freedom per band must stay under its 0.1 % critical
// value, and the same counts against "4 per mm² of UV chart" (no Jacobian correction) must fail it.
TEST(NashijiCurved, FlakesFollowTheDensityPerAreaOfTheRealSurface) {
  const NashijiScene scene = natsume();
  const NashijiSurface& piece = scene.surfaces[0];
  auto chart = SurfaceChart::make(*piece.mesh, piece.model, "natsume");
  ASSERT_TRUE(chart.ok()) << chart.error().message;
  EXPECT_TRUE(chart->wraps_u());
  NashijiCoat coat = default_nashiji_coat();
  coat.layers.resize(1);
  coat.layers[0].density_per_m2 = 4e6;
  coat.seed = 11;
  auto flakes = flakes_of_chart(coat, *chart);
  ASSERT_TRUE(flakes.ok()) << flakes.error().message;

  // The rings' v, and each band's real and chart area (bands of 12 rings).
  const Mesh& mesh = *piece.mesh;
  std::vector<float> rings;
  for (const glm::vec2& uv : mesh.uvs) rings.push_back(uv.y);
  std::sort(rings.begin(), rings.end());
  rings.erase(std::unique(rings.begin(), rings.end()), rings.end());
  constexpr std::size_t kRingsPerBand = 12;
  const std::size_t bands = (rings.size() - 1 + kRingsPerBand - 1) / kRingsPerBand;
  auto band_of = [&](float v) {
    const auto ring = static_cast<std::size_t>(std::upper_bound(rings.begin(), rings.end(), v) - rings.begin());
    return std::min(bands - 1, (ring == 0 ? 0 : ring - 1) / kRingsPerBand);
  };
  std::vector<double> area(bands, 0.0), uv_area(bands, 0.0), observed(bands, 0.0);
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
    const glm::vec2 ua = mesh.uvs[t.x], ub = mesh.uvs[t.y], uc = mesh.uvs[t.z];
    const std::size_t band = band_of((ua.y + ub.y + uc.y) / 3.0f);
    area[band] += 0.5 * glm::length(glm::cross(b - a, c - a));
    uv_area[band] += 0.5 * std::abs((ub.x - ua.x) * (uc.y - ua.y) - (uc.x - ua.x) * (ub.y - ua.y));
  }
  const glm::dvec2 l = chart->lengths();
  std::size_t counted = 0;
  for (const Flake& f : flakes->flakes) {
    if (f.centre.x < 0.0f || f.centre.x >= l.x) continue;  // the seam's repeats
    observed[band_of(static_cast<float>(f.centre.y / l.y))] += 1.0;
    ++counted;
  }
  double chi2 = 0.0, chi2_uv = 0.0, total_area = 0.0;
  for (std::size_t b = 0; b < bands; ++b) {
    const double expected = 4e6 * area[b], expected_uv = 4e6 * uv_area[b] * l.x * l.y;
    total_area += area[b];
    if (expected > 0) chi2 += (observed[b] - expected) * (observed[b] - expected) / expected;
    if (expected_uv > 0) chi2_uv += (observed[b] - expected_uv) * (observed[b] - expected_uv) / expected_uv;
  }
  // The 0.1 % critical value of χ² with k degrees of freedom, by Wilson–Hilferty.
  const double k = static_cast<double>(bands), z = 3.09;
  const double critical = k * std::pow(1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k)), 3.0);
  std::printf(
      "natsume: %zu flakes over %.5f m² (expected %.0f), %zu bands: chi2 %.1f (critical %.1f), per UV area %.1f\n",
      counted, total_area, 4e6 * total_area, bands, chi2, critical, chi2_uv);
  EXPECT_LT(chi2, critical);
  EXPECT_GT(chi2_uv, critical);
  EXPECT_NEAR(static_cast<double>(counted), 4e6 * total_area, 4.0 * std::sqrt(4e6 * total_area));
}

// A window of the projection 4× narrower — the zoom — against the 4×-resolution full view's crop of it: the
// same rays, so the same flakes in the same places but for the odd ray grazing a flake's outline.
TEST(NashijiCurved, AZoomedRegionOfTheNatsumeShowsTheSameFlakesInTheSamePlaces) {
  ThreadPool pool(2);
  const NashijiScene scene = natsume();
  NashijiOptions options;
  options.spp = 1;
  auto tracer = make_nashiji_tracer(scene, options, pool);
  ASSERT_TRUE(tracer.ok()) << tracer.error().message;
  constexpr int kW = 640, kH = 480, kZw = 160, kZh = 120;
  const glm::mat4 view = nashiji_view(scene, 0.0f, scene.pitch_deg, scene.distance);
  const glm::mat4 projection = projection_of(scene, kW, kH);
  const ImageRgbaF full = (*tracer)->render(view, projection, kW, kH, pool);
  // The zoom: window pixels [x0, x0 + kZw) × [y0, y0 + kZh) of the full view (y up), on the wall below the top.
  const int x0 = 300, y0 = 160;
  auto ndc = [](int p, int n) { return -1.0f + 2.0f * static_cast<float>(p) / static_cast<float>(n); };
  const float ax = ndc(x0, kW), bx = ndc(x0 + kZw, kW), ay = ndc(y0, kH), by = ndc(y0 + kZh, kH);
  glm::mat4 window(1.0f);
  window[0][0] = 2.0f / (bx - ax);
  window[3][0] = -(bx + ax) / (bx - ax);
  window[1][1] = 2.0f / (by - ay);
  window[3][1] = -(by + ay) / (by - ay);
  const ImageRgbaF zoom = (*tracer)->render(view, window * projection, kZw, kZh, pool);
  int differ = 0, sparkles = 0;
  for (int y = 0; y < kZh; ++y)
    for (int x = 0; x < kZw; ++x) {
      const RgbaF a = zoom.at(x, y), b = full.at(x0 + x, kH - (y0 + kZh) + y);
      const float la = luminance(a), lb = luminance(b);
      if (std::abs(la - lb) > 0.01f * std::max(lb, 0.01f)) ++differ;
      if (lb > 0.05f) ++sparkles;
    }
  std::printf("zoom on the natsume: %d of %d pixels differ by more than 1 %%, %d sparkle\n", differ, kZw * kZh,
              sparkles);
  EXPECT_GT(sparkles, 20);             // the region holds flakes to compare
  EXPECT_LE(differ, kZw * kZh / 200);  // 0.5 %
}

// On a plane the curved path is the flat panel's: the built-in lid as a quad mesh lying where the lid's top is,
// its chart the panel (j = 1 everywhere), the same coat and motif.
TEST(NashijiCurved, OnAPlaneTheCurvedPathGivesTheFlatPanelsPicture) {
  ThreadPool pool(2);
  const NashijiScene lid = builtin_nashiji_scene();
  NashijiOptions options;
  options.spp = 1;
  auto flat = make_nashiji_tracer(lid, options, pool);
  ASSERT_TRUE(flat.ok()) << flat.error().message;
  NashijiScene curved = lid;
  NashijiSurface quad;
  const glm::vec2 size(lid.panel.size_m);
  quad.mesh = std::make_shared<const Mesh>(make_quad(size.x, size.y));
  const float top = static_cast<float>(coat_thickness_m(lid.panel.coat));
  quad.model = lid.panel.placement * glm::translate(glm::mat4(1.0f), glm::vec3(0.5f * size.x, 0.5f * size.y, top));
  quad.coat = lid.panel.coat;
  quad.motif = lid.panel.motif;
  quad.motif_metal = lid.panel.motif_metal;
  curved.surfaces = {quad};
  auto on_mesh = make_nashiji_tracer(curved, options, pool);
  ASSERT_TRUE(on_mesh.ok()) << on_mesh.error().message;
  EXPECT_EQ((*on_mesh)->flake_count(), (*flat)->flake_count());
  constexpr int kW = 320, kH = 240;
  const glm::mat4 view = nashiji_view(lid, 0.0f, lid.pitch_deg, lid.distance);
  const glm::mat4 projection = projection_of(lid, kW, kH);
  const ImageRgbaF a = (*flat)->render(view, projection, kW, kH, pool);
  const ImageRgbaF b = (*on_mesh)->render(view, projection, kW, kH, pool);
  int differ = 0, lit = 0;
  double worst = 0.0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const float la = luminance(a.at(x, y)), lb = luminance(b.at(x, y));
      const float d = std::abs(la - lb) / std::max(la, 0.01f);
      worst = std::max(worst, static_cast<double>(d));
      if (d > 0.02f) ++differ;
      if (a.at(x, y).a > 0.0f) ++lit;
    }
  std::printf("plane: %d of %d panel pixels differ by more than 2 %% (largest %.3g)\n", differ, lit, worst);
  EXPECT_GT(lit, kW * kH / 10);
  EXPECT_LE(differ, lit / 200);  // 0.5 %: rays grazing a flake's outline, float rounding of the two frames
}

// The built-in natsume at 96×72, 2 spp, against fixtures/nashiji/natsume-96x72.png (radiance × 4 in sRGB):
// at most 1 % of pixels more than 24 levels apart in some channel, and a mean difference under 1.5 levels —
// room for float rounding across compilers (a grazing ray that flips flakes changes a pixel wholly), none for a
// change in the coat, the chart or the shading. URUSHI_UPDATE_GOLDEN=1 rewrites the fixture.
TEST(NashijiCurved, TheBuiltInNatsumeMatchesItsGoldenImage) {
  ThreadPool pool(2);
  const NashijiScene scene = natsume();
  NashijiOptions options;
  options.spp = 2;
  auto tracer = make_nashiji_tracer(scene, options, pool);
  ASSERT_TRUE(tracer.ok()) << tracer.error().message;
  const glm::mat4 view = nashiji_view(scene, 0.0f, scene.pitch_deg, scene.distance);
  const ImageRgba8 picture = encoded((*tracer)->render(view, projection_of(scene, 96, 72), 96, 72, pool));
  const fs::path golden = fs::path(URUSHI_FIXTURES) / "nashiji" / "natsume-96x72.png";
  if (const char* update = std::getenv("URUSHI_UPDATE_GOLDEN"); update && std::string(update) == "1") {
    ASSERT_TRUE(write_png(golden, picture).ok());
  }
  auto expected = read_png(golden);
  ASSERT_TRUE(expected.ok()) << expected.error().message;
  ASSERT_EQ(expected->width(), 96);
  int far = 0;
  double sum = 0.0;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) {
      const Rgba8 p = picture.at(x, y), q = expected->at(x, y);
      const int d = std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b)});
      far += d > 24;
      sum += (std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b)) / 3.0;
    }
  if (far > 96 * 72 / 100 || sum / (96 * 72) >= 1.5) {
    const fs::path actual = fs::path(URUSHI_TEST_OUTPUT) / "natsume-96x72-actual.png";
    (void)write_png(actual, picture);
    ADD_FAILURE() << far << " pixels more than 24 levels off, mean " << sum / (96 * 72) << "; actual in " << actual;
  }
}

TEST(NashijiCurved, TheNashijiExhibitExampleParsesAndRenders) {
  ThreadPool pool(2);
  auto exhibit = read_nashiji_exhibit(fs::path(URUSHI_EXHIBITS) / "nashiji_cup.json");
  ASSERT_TRUE(exhibit.ok()) << exhibit.error().message;
  EXPECT_EQ(exhibit->scene.surfaces.size(), 2u);
  EXPECT_EQ(exhibit->scene.lights.size(), 2u);
  NashijiOptions options;
  options.spp = 1;
  auto tracer = make_nashiji_tracer(exhibit->scene, options, pool);
  ASSERT_TRUE(tracer.ok()) << tracer.error().message;
  const glm::mat4 view =
      nashiji_view(exhibit->scene, exhibit->home_yaw_deg, exhibit->scene.pitch_deg, exhibit->scene.distance);
  const ImageRgbaF picture = (*tracer)->render(view, projection_of(exhibit->scene, 96, 60), 96, 60, pool);
  int covered = 0, sparkles = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 96; ++x) {
      covered += picture.at(x, y).a > 0.5f;
      sparkles += luminance(picture.at(x, y)) > 0.05f;
    }
  EXPECT_GT(covered, 96 * 60 / 10);
  EXPECT_GT(sparkles, 3);
}

// One line, naming the file, the key and the problem, before any flake is made.
TEST(NashijiCurved, BadInputIsOneLineNamingTheFileAndTheProblem) {
  const fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "nashiji_curved_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(URUSHI_FIXTURES) / "nashiji" / "no_uv.obj", dir / "no_uv.obj");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  auto message = [](const fs::path& file) {
    auto e = read_nashiji_exhibit(file);
    EXPECT_FALSE(e.ok());
    const std::string m = e.ok() ? std::string() : e.error().message;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
  };
  const std::string head = R"({"format": "urushi-exhibit 1", "pieces": [)";
  const fs::path no_uv =
      write("no_uv.json", head + R"({"mesh": "no_uv.obj", "nashiji": {"format": "urushi-nashiji 1"}}]})");
  EXPECT_EQ(message(no_uv), no_uv.string() + ": pieces[0].mesh: " + (dir / "no_uv.obj").string() +
                                ": the mesh's texture coordinates are all the same point (no UV map), and a nashiji "
                                "coat is laid over its UV map");
  const fs::path missing = write("missing.json", head + R"({"shape": "natsume", "nashiji": "coat.json"}]})");
  EXPECT_EQ(message(missing), missing.string() + ": pieces[0].nashiji: no such file 'coat.json' (looked for " +
                                  (dir / "coat.json").string() + ")");
  const fs::path bad_inline =
      write("bad_inline.json",
            head + R"({"shape": "natsume", "nashiji": {"format": "urushi-nashiji 1", "layers": [{"density": -3}]}}]})");
  EXPECT_EQ(message(bad_inline), bad_inline.string() + ": pieces[0].nashiji.layers[0].density: must be >= 0, got -3");
  write("bad_coat.json", R"({"format": "urushi-nashiji 1", "layers": [{"densty": 3}]})");
  const fs::path bad_file = write("bad_file.json", head + R"({"shape": "natsume", "nashiji": "bad_coat.json"}]})");
  EXPECT_EQ(message(bad_file), bad_file.string() + ": pieces[0].nashiji: " + (dir / "bad_coat.json").string() +
                                   ": layers[0].densty: unknown key 'densty' (did you mean 'density'?)");
  const fs::path wrong_type = write("wrong_type.json", head + R"({"shape": "natsume", "nashiji": 3}]})");
  EXPECT_NE(message(wrong_type).find("pieces[0].nashiji: expected a nashiji coat file"), std::string::npos);
  const fs::path none = write("none.json", head + R"({"shape": "natsume"}]})");
  EXPECT_NE(message(none).find("pieces: no piece has a nashiji coat"), std::string::npos);
  // A mesh without UVs given to the tracer directly.
  Mesh flat = make_quad(0.1f, 0.1f);
  for (glm::vec2& uv : flat.uvs) uv = glm::vec2(0.0f);
  EXPECT_FALSE(SurfaceChart::make(flat, glm::mat4(1.0f), "flat.obj").ok());
}

}  // namespace
}  // namespace urushi
