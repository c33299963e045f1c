// Nashiji coat files (core/nashiji/coat_file.h, docs/nashiji_file.md): the built-in lid's description written
// and read back is the same coat, and written again is the same text; absent keys take coat.h's defaults; and
// every kind of bad input the issue lists — negative densities and thicknesses, flakes larger than their
// layer, shape exponents <= 0, a flake count over the budget, a density map that cannot be read, unknown keys
// — comes back as one line naming the file, the key as the file spells it, and the problem.
#include "core/nashiji/coat_file.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "core/base/atomic_file.h"
#include "core/image/image_io.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(URUSHI_TEST_OUTPUT) / "coat_file" / info->name();
  static fs::path made;
  if (made != d) {
    fs::remove_all(d);
    fs::create_directories(d);
    made = d;
  }
  return d;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path write_text(const std::string& name, const std::string& text) {
  const fs::path file = scratch() / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

void expect_same_layer(const NashijiLayer& a, const NashijiLayer& b, const std::string& which) {
  SCOPED_TRACE(which);
  EXPECT_EQ(a.thickness_m, b.thickness_m);
  EXPECT_EQ(a.density_per_m2, b.density_per_m2);
  EXPECT_EQ(a.density_map.has_value(), b.density_map.has_value());
  if (a.density_map && b.density_map) {
    EXPECT_EQ(a.density_map->extent_m, b.density_map->extent_m);
  }
  EXPECT_EQ(a.depth.model, b.depth.model);
  EXPECT_EQ(a.depth.mean, b.depth.mean);
  EXPECT_EQ(a.depth.spread, b.depth.spread);
  EXPECT_EQ(a.size.median_half_width_m, b.size.median_half_width_m);
  EXPECT_EQ(a.size.sigma_ln, b.size.sigma_ln);
  EXPECT_EQ(a.size.aspect, b.size.aspect);
  EXPECT_EQ(a.size.thickness_ratio, b.size.thickness_ratio);
  // The file holds degrees: radians → degrees → radians may move the last bit.
  EXPECT_NEAR(a.tilt.sigma_rad, b.tilt.sigma_rad, 1e-15);
  EXPECT_EQ(a.alloy.gold, b.alloy.gold);
  EXPECT_EQ(a.alloy.silver, b.alloy.silver);
  EXPECT_EQ(a.alloy.electrum, b.alloy.electrum);
  EXPECT_EQ(a.shape.e1, b.shape.e1);
  EXPECT_EQ(a.shape.e2, b.shape.e2);
  EXPECT_EQ(a.absorption_per_m, b.absorption_per_m);
  EXPECT_EQ(a.index_of_refraction, b.index_of_refraction);
}

void expect_same_coat(const NashijiCoat& a, const NashijiCoat& b) {
  ASSERT_EQ(a.layers.size(), b.layers.size());
  for (std::size_t i = 0; i < a.layers.size(); ++i)
    expect_same_layer(a.layers[i], b.layers[i], "layers[" + std::to_string(i) + "]");
  EXPECT_EQ(a.varnish.thickness_m, b.varnish.thickness_m);
  EXPECT_EQ(a.varnish.absorption_per_m, b.varnish.absorption_per_m);
  EXPECT_EQ(a.varnish.index_of_refraction, b.varnish.index_of_refraction);
  EXPECT_EQ(a.ground_colour, b.ground_colour);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.patch_side_m, b.patch_side_m);
}

constexpr const char* kHead = R"({"format": "urushi-nashiji 1", )";

TEST(CoatFile, TheBuiltInLidWrittenAndReadBackIsTheSameCoat) {
  const NashijiDescription builtin = builtin_nashiji_description();
  ASSERT_TRUE(builtin.motif);
  ASSERT_TRUE(builtin.coat.layers.at(0).density_map);
  const fs::path file = scratch() / "lid.json";
  ASSERT_TRUE(write_nashiji(builtin, file).ok());
  // The three layers share one density map: one picture beside the file, and the motif.
  EXPECT_TRUE(fs::exists(scratch() / "lid-motif.png"));
  EXPECT_TRUE(fs::exists(scratch() / "lid-density-0.png"));
  EXPECT_FALSE(fs::exists(scratch() / "lid-density-1.png"));

  auto read = read_nashiji(file);
  ASSERT_TRUE(read.ok()) << read.error().message;
  expect_same_coat(read->coat, builtin.coat);
  EXPECT_EQ(read->size_m, builtin.size_m);
  EXPECT_EQ(read->motif_brdf, builtin.motif_brdf);
  ASSERT_TRUE(read->motif);
  ASSERT_EQ(read->motif->width(), builtin.motif->width());
  ASSERT_EQ(read->motif->height(), builtin.motif->height());
  float worst = 0;
  for (int y = 0; y < builtin.motif->height(); ++y)
    for (int x = 0; x < builtin.motif->width(); ++x)
      worst = std::max(worst, std::abs(read->motif->at(x, y).a - builtin.motif->at(x, y).a));
  EXPECT_LE(worst, 0.5f / 65535 + 1e-6f);  // 16-bit PNG
  EXPECT_GT(read->motif->at(builtin.motif->width() * 68 / 100, builtin.motif->height() * 4 / 10).a, 0.99f);

  // The density map read back is the built-in one to 16 bits.
  for (std::size_t i = 0; i < builtin.coat.layers.size(); ++i) {
    const auto& map = read->coat.layers[i].density_map;
    ASSERT_TRUE(map);
    ASSERT_TRUE(std::holds_alternative<fs::path>(map->image));
    EXPECT_EQ(std::get<fs::path>(map->image), scratch() / "lid-density-0.png");
    auto from_file = load_density_map(*map, "read");
    auto in_memory = load_density_map(*builtin.coat.layers[i].density_map, "builtin");
    ASSERT_TRUE(from_file.ok() && in_memory.ok());
    EXPECT_NEAR(from_file->mean(), in_memory->mean(), 1e-5);
    EXPECT_NEAR(from_file->at(0.068, 0.036), 0.0, 1e-6);  // the moon's centre: no flakes
    EXPECT_NEAR(from_file->at(0.01, 0.01), 1.0, 1e-6);
  }

  // Written again from what was read, now with file paths, the description is the same text.
  const fs::path again = scratch() / "again.json";
  ASSERT_TRUE(write_nashiji(*read, again).ok());
  std::string first = slurp(file), second = slurp(again);
  EXPECT_EQ(first, second);
  EXPECT_NE(first.find("\"format\": \"urushi-nashiji 1\""), std::string::npos);
}

TEST(CoatFile, AbsentKeysTakeTheDefaults) {
  auto bare = read_nashiji(write_text("bare.json", R"({"format": "urushi-nashiji 1"})"));
  ASSERT_TRUE(bare.ok()) << bare.error().message;
  expect_same_coat(bare->coat, default_nashiji_coat());
  EXPECT_EQ(bare->size_m, glm::dvec2(0.10, 0.06));
  EXPECT_FALSE(bare->motif);

  // Given layers start from NashijiLayer{}; an alloy is given whole; the tilt is in degrees.
  auto some = read_nashiji(write_text("some.json", std::string(kHead) + R"(
    "panel": {"size": [0.2, 0.1], "seed": 7},
    "ground": "#000000",
    "layers": [{}, {"density": 1e6, "alloy": {"silver": 1}, "tilt": {"sigma": 6},
                    "depth": {"model": "truncated_normal", "mean": 0.1}}]})"));
  ASSERT_TRUE(some.ok()) << some.error().message;
  ASSERT_EQ(some->coat.layers.size(), 2u);
  expect_same_layer(some->coat.layers[0], NashijiLayer{}, "layers[0]");
  NashijiLayer expected;
  expected.density_per_m2 = 1e6;
  expected.alloy = {0.0, 1.0, 0.0};
  expected.tilt.sigma_rad = 6 * std::numbers::pi / 180;
  expected.depth = {DepthModel::kTruncatedNormal, 0.1, DepthDistribution{}.spread};
  expect_same_layer(some->coat.layers[1], expected, "layers[1]");
  EXPECT_EQ(some->coat.seed, 7u);
  EXPECT_EQ(some->coat.ground_colour, glm::vec3(0.0f));
  EXPECT_EQ(some->coat.varnish.thickness_m, TopVarnish{}.thickness_m);
  EXPECT_EQ(some->size_m, glm::dvec2(0.2, 0.1));
}

TEST(CoatFile, ADensityMapSpansThePanelUnlessGivenAnExtent) {
  ASSERT_TRUE(write_image(scratch() / "grey.png", ImageRgba8(4, 4, Rgba8{128, 128, 128, 255})).ok());
  auto read = read_nashiji(write_text("map.json", std::string(kHead) + R"(
    "panel": {"size": [0.05, 0.04]},
    "layers": [{"density_map": {"image": "grey.png"}},
               {"density_map": {"image": "grey.png", "extent": [0.01, 0.02]}}]})"));
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(std::get<fs::path>(read->coat.layers[0].density_map->image), scratch() / "grey.png");
  EXPECT_EQ(read->coat.layers[0].density_map->extent_m, glm::dvec2(0.05, 0.04));
  EXPECT_EQ(read->coat.layers[1].density_map->extent_m, glm::dvec2(0.01, 0.02));
}

TEST(CoatFile, ThePanelLiesFlatCentredOnTheOriginWithTheMotifsMetal) {
  auto panel = nashiji_panel(builtin_nashiji_description());
  ASSERT_TRUE(panel.ok()) << panel.error().message;
  ASSERT_TRUE(panel->motif_metal);
  const glm::vec4 centre = panel->placement * glm::vec4(0.05f, 0.03f, 0.0f, 1.0f);
  EXPECT_NEAR(glm::length(glm::vec3(centre)), 0.0f, 1e-6f);
  const glm::vec4 up = panel->placement * glm::vec4(0, 0, 1, 0);  // the coat's normal is the room's +y
  EXPECT_NEAR(up.y, 1.0f, 1e-6f);
  auto plain = nashiji_panel(NashijiDescription{});
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain->motif);
}

struct BadCase {
  const char* body;     // after kHead
  const char* key;      // as the file spells it
  const char* problem;  // part of the message
};

// Each kind of bad input, with the key the message must name.
const BadCase kBadCases[] = {
    {R"("layers": [{}, {"density": -3}]})", "layers[1].density", "must be >= 0, got -3"},
    {R"("layers": [{"thickness": -0.001}]})", "layers[0].thickness", "must be > 0, got -0.001"},
    {R"("varnish": {"thickness": -1e-4}})", "varnish.thickness", "must be >= 0"},
    // Flakes of 0.15 mm half-width tilted by 12° stand 0.07 mm high: a 0.05 mm layer cannot hold them.
    {R"("layers": [{"thickness": 5e-5}]})", "layers[0].thickness", "cannot hold flakes"},
    // The size tail lying flat: a = 0.15 mm · e^(3.09·1) ≈ 3.3 mm, c/a = 0.5 → 3.3 mm thick.
    {R"("layers": [{"size": {"sigma_ln": 1, "thickness_ratio": 0.5}, "tilt": {"sigma": 0}}]})", "layers[0].thickness",
     "thinner than its largest flakes"},
    {R"("layers": [{"shape": {"e1": 0}}]})", "layers[0].shape.e1", "must be > 0, got 0"},
    {R"("layers": [{}, {}, {"shape": {"e2": -0.5}}]})", "layers[2].shape.e2", "must be > 0"},
    {R"("layers": [{"density": 1e12}]})", "layers", "over the budget"},
    {R"("layers": [{"density_map": {"image": "missing.png"}}]})", "layers[0].density_map.image", "no such file"},
    {R"("layers": [{"density_map": {"image": "text.png"}}]})", "layers[0].density_map.image", "not a PNG"},
    {R"("layers": [{"density_map": {"image": "black.png"}}]})", "layers[0].density_map.image", "black everywhere"},
    {R"("layers": [{"density_map": {"image": "black.png", "extent": [0, 1]}}]})", "layers[0].density_map.extent[0]",
     "must be > 0"},
    {R"("layers": [{"densty": 3}]})", "layers[0].densty", "did you mean 'density'"},
    {R"("colour": 3})", "colour", "unknown key"},
    {R"("layers": [{"thickness": "thin"}]})", "layers[0].thickness", "expected a number"},
    {R"("layers": [{"alloy": {"gold": 0}}]})", "layers[0].alloy", "weights are all 0"},
    {R"("layers": [{"tilt": {"sigma": 100}}]})", "layers[0].tilt.sigma", "must be in [0, 90], got 100"},
    {R"("layers": [{"depth": {"mean": 0.2}}]})", "layers[0].depth.mean", "only the truncated_normal model"},
    {R"("layers": [{"depth": {"model": "normal"}}]})", "layers[0].depth.model",
     "'normal' is not one of uniform, truncated_normal"},
    {R"("layers": [{"size": {"aspect": 1.5}}]})", "layers[0].size.aspect", "must be in (0, 1], got 1.5"},
    {R"("layers": [{"ior": 5}]})", "layers[0].ior", "must be in [1, 3]"},
    {R"("layers": [{"absorption": [1, -2, 3]}]})", "layers[0].absorption[1]", "must be >= 0"},
    {R"("layers": []})", "layers", "expected an array of 1 to 255 layers"},
    {R"("ground": "#12345"})", "ground", "expected a colour"},
    {R"("ground": [0.5, 2, 0]})", "ground[1]", "must be in [0, 1]"},
    {R"("panel": {"size": [0, 0.1]}})", "panel.size[0]", "must be in (0, 10], got 0"},
    {R"("panel": {"seed": -1}})", "panel.seed", "whole number"},
    {R"("panel": {"motif": "missing.png"}})", "panel.motif", "no such file"},
    {R"("panel": {"motif": "text.png"}})", "panel.motif", "not a PNG"},
    {R"("panel": {"motif_brdf": "gold-metallic-paint"}})", "panel.motif_brdf", "no motif"},
    {R"("panel": {"motif": "black.png", "motif_brdf": "gold"}})", "panel.motif_brdf", "is not one of"},
    {R"("panel": {"patch_side": 0}})", "panel.patch_side", "must be in (0, 1]"},
};

TEST(CoatFile, EachBadInputIsOneLineNamingTheFileAndTheKey) {
  std::ofstream(scratch() / "text.png") << "not a picture\n";
  ASSERT_TRUE(write_image(scratch() / "black.png", ImageRgba8(4, 4, Rgba8{0, 0, 0, 255})).ok());
  for (std::size_t i = 0; i < std::size(kBadCases); ++i) {
    const BadCase& c = kBadCases[i];
    const fs::path file = write_text("bad" + std::to_string(i) + ".json", std::string(kHead) + c.body);
    auto read = read_nashiji(file);
    ASSERT_FALSE(read.ok()) << c.body;
    const std::string& m = read.error().message;
    EXPECT_EQ(m.rfind(file.string() + ": " + c.key + ": ", 0), 0u) << c.body << "\n" << m;
    EXPECT_NE(m.find(c.problem), std::string::npos) << c.body << "\n" << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

// Coats that hung: a patch_side so small that visiting the patches takes hours, a flake too small for a float
// (the tracer's index doubled a zero cell size forever), and a patch far larger than the piece, drawn whole
// at its density. Each is now refused by validate, in well under a second, naming the key.
TEST(CoatFile, CoatsThatWouldTakeHoursAreRefused) {
  const struct {
    const char* file;
    std::string says;
  } cases[] = {
      {"nashiji-patch-side.json",
       ": panel.patch_side: 0.0025 mm cuts the piece into 2.88e+09 patches over its layers, over the bound of 1e+07"},
      {"nashiji-tiny-flakes.json", ": layers[0].size.median_half_width: must be ≥ 1e-06 m (1 µm), got 1e-300"},
      {"nashiji-huge-patch.json", ": layers: about 5e+08 flakes drawn before thinning"},
  };
  for (const auto& c : cases) {
    const fs::path file = fs::path(URUSHI_FIXTURES) / "hostile" / c.file;
    const auto start = std::chrono::steady_clock::now();
    auto read = read_nashiji(file);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_FALSE(read.ok()) << c.file;
    EXPECT_EQ(read.error().message.rfind(file.string() + c.says, 0), 0u) << read.error().message;
    EXPECT_EQ(read.error().message.find('\n'), std::string::npos);
    EXPECT_LT(seconds, 1.0) << c.file;
  }
  // The bound is on the work, not the key: the built-in panel at 0.05 mm patches is accepted.
  auto fine = parse_nashiji(R"({"format": "urushi-nashiji 1", "panel": {"patch_side": 5e-5}})", "fine.json");
  EXPECT_TRUE(fine.ok()) << fine.error().message;
}

TEST(CoatFile, TheBudgetIsTheCallersAndTheFormatAndSyntaxAreChecked) {
  // The default coat on the default 10 × 6 cm panel: (3 + 4 + 6)·10⁶ per m² × 0.006 m² = 78,000 flakes.
  const std::string bare = R"({"format": "urushi-nashiji 1"})";
  EXPECT_TRUE(parse_nashiji(bare, "a.json", 1'000'000).ok());
  auto over = parse_nashiji(bare, "a.json", 1'000);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.error().message.rfind("a.json: layers: about ", 0), 0u) << over.error().message;

  auto format = parse_nashiji(R"({"format": "urushi-exhibit 1"})", "b.json");
  ASSERT_FALSE(format.ok());
  EXPECT_EQ(format.error().message.rfind("b.json: format: ", 0), 0u) << format.error().message;
  auto missing = parse_nashiji(R"({"layers": [{}]})", "c.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message.rfind("c.json: format: missing", 0), 0u) << missing.error().message;
  auto syntax = parse_nashiji("{\"format\": \"urushi-nashiji 1\",\n  \"layers\": [}", "d.json");
  ASSERT_FALSE(syntax.ok());
  EXPECT_EQ(syntax.error().message.rfind("d.json:2:", 0), 0u) << syntax.error().message;
  EXPECT_EQ(syntax.error().message.find('\n'), std::string::npos);
  auto none = read_nashiji(scratch() / "nowhere.json");
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("nowhere.json: no such file"), std::string::npos);
  fs::create_directories(scratch() / "folder.json");
  EXPECT_EQ(read_nashiji(scratch() / "folder.json").error().message,
            (scratch() / "folder.json").string() + ": not a regular file");
  const fs::path big = write_text("big.json", "{}" + std::string(kMaxNashijiFileBytes, ' '));
  EXPECT_EQ(read_nashiji(big).error().message,
            big.string() + ": too large for a nashiji description (1048578 bytes, at most 1048576)");
}

}  // namespace
}  // namespace urushi
