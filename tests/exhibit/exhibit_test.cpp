// Exhibit files: good files read into exactly the expected Exhibit (defaults filled in), every kind of bad file
// refused with one line naming the file, the key and the problem, paths resolved against the exhibit's folder,
// the texture memory budget checked from headers alone, the built-in exhibit equal to exhibits/builtin.json,
// and every exhibit in exhibits/ reading and loading.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/exhibit/builtin.h"
#include "core/exhibit/image_header.h"
#include "core/exhibit/load.h"
#include "core/exhibit/parse.h"
#include "core/image/colour.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

const fs::path kFixtures = fs::path(URUSHI_FIXTURES) / "exhibit";
const fs::path kExhibits = fs::path(URUSHI_EXHIBITS);

glm::vec3 srgb(unsigned code) {
  return {srgb8_to_linear(static_cast<std::uint8_t>(code >> 16)), srgb8_to_linear(static_cast<std::uint8_t>(code >> 8)),
          srgb8_to_linear(static_cast<std::uint8_t>(code))};
}

Exhibit read_ok(const fs::path& path) {
  auto e = read_exhibit(path);
  EXPECT_TRUE(e.ok()) << (e.ok() ? "" : e.error().message);
  return e.ok() ? *e : Exhibit{};
}

TEST(Parse, MinimalFileGetsEveryDefault) {
  const fs::path file = kFixtures / "good/minimal.json";
  Exhibit expected;
  expected.source = file;
  Piece bowl;
  bowl.name = "piece 1";
  bowl.shape = "bowl";
  expected.pieces = {bowl};
  expected.lights = default_lights();
  const Exhibit e = read_ok(file);
  EXPECT_EQ(e, expected);
  // The documented defaults (docs/exhibit.md), spelled out once more so that a silent change shows up here.
  EXPECT_EQ(e.attract.turntable_speed_deg_s, 5.6f);
  EXPECT_EQ(e.attract.resume_delay_s, 3.0f);
  EXPECT_EQ(e.attract.idle_timeout_s, 90.0f);
  EXPECT_EQ(e.coat.ior, 1.5f);
  EXPECT_EQ(e.pieces[0].texture, TextureKind::kBuiltin);
  EXPECT_EQ(e.pieces[0].brdf, "gold-metallic-paint");
  EXPECT_EQ(e.tone_mapping, ToneMapping::kAces);
  EXPECT_EQ(e.kiosk.quit, (KeyChord{true, true, true, false, "q"}));
  EXPECT_EQ(e.kiosk.frame_size, glm::ivec2(1280, 720));
  EXPECT_TRUE(e.kiosk.fullscreen);
}

TEST(Parse, FullFileSetsEveryKey) {
  const fs::path file = kFixtures / "good/full.json";
  const fs::path assets = (kFixtures / "assets").lexically_normal();
  Exhibit x;
  x.source = file;
  x.title = "Inro with autumn grasses";
  x.caption = "Edo period, 18th century.\nGold and silver hiramakie on black urushi.";
  Piece a;
  a.name = "case";
  a.mesh = assets / "cube.obj";
  a.placement = {{0.01f, 0.02f, -0.03f}, {90.0f, 45.0f, -10.0f}, glm::vec3(0.05f)};
  a.texture = TextureKind::kFile;
  a.texture_file = assets / "makie.png";
  a.urushi = srgb(0x200000);
  a.brdf = "silver-metallic-paint";
  Piece b;
  b.name = "stand";
  b.shape = "tray";
  b.placement.scale = {1.0f, 0.5f, 2.0f};
  b.texture = TextureKind::kNone;
  b.urushi = {0.5f, 0.25f, 0.125f};
  b.brdf = "gold-paint";
  Piece c;
  c.name = "piece 3";
  c.shape = "box-lid";
  c.texture = TextureKind::kFile;
  c.texture_file = assets / "makie.jpg";
  Piece d;
  d.name = "piece 4";
  d.shape = "cup";
  x.pieces = {a, b, c, d};
  x.coat = {1.6f, 0.8f, srgb(0xfff0c0)};
  ExhibitLight head;
  head.frame = ExhibitLight::Frame::kCamera;
  head.direction = {0, 0, 1};
  head.intensity = 3.0f;
  ExhibitLight lamp;
  lamp.kind = ExhibitLight::Kind::kPoint;
  lamp.position = {1, 2, 3};
  lamp.colour = {1.0f, 0.5f, 0.25f};
  lamp.intensity = 20.0f;
  lamp.falloff = {1.0f, 0.0f, 0.5f};
  x.lights = {head, lamp};
  x.camera = {40.0f, {0.0f, 0.1f, 0.0f}, 30.0f, 10.0f, 0.8f, {-90.0f, 90.0f}, {0.0f, 60.0f}, {0.5f, 2.0f}};
  x.background = srgb(0x102030);
  x.exposure_ev = -1.5f;
  x.tone_mapping = ToneMapping::kReinhard;
  x.attract = {-10.0f, 5.0f, 2.0f, 120.0f, 4.0f};
  x.kiosk = {{1920, 1080}, false, true, 64, KeyChord{true, false, false, true, "f12"}};
  // The medium preset (anisotropy 16, one sample) with its samples overridden.
  x.quality = {QualityLevel::kMedium, 4, 16, true, 512, true, 30.0f, false};
  EXPECT_EQ(read_ok(file), x);
}

TEST(Parse, PathsResolveAgainstTheExhibitsFolder) {
  // The fixture names "../../assets/...", which exists only relative to its own folder, not to the test's.
  const Exhibit e = read_ok(kFixtures / "good/nested/relative.json");
  ASSERT_EQ(e.pieces.size(), 1u);
  EXPECT_EQ(e.pieces[0].mesh, (kFixtures / "assets/cube.obj").lexically_normal());
  EXPECT_EQ(e.pieces[0].texture_file, (kFixtures / "assets/makie.jpg").lexically_normal());
  EXPECT_FALSE(fs::exists("../../assets/cube.obj"));
  auto loaded = load_exhibit(e);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->pieces[0].mesh->triangles.size(), 12u);
  EXPECT_EQ(loaded->pieces[0].texture->width(), 16);
}

TEST(Parse, WrittenOutAndReadBackIsTheSame) {
  const fs::path folder = fs::path(URUSHI_TEST_OUTPUT) / "exhibit";
  fs::create_directories(folder);
  for (const char* name : {"good/full.json", "good/minimal.json"}) {
    const Exhibit e = read_ok(kFixtures / name);
    // Written into another folder, so the relative paths have to be rewritten to still find the assets.
    const fs::path out = folder / (std::string(fs::path(name).stem()) + "_written.json");
    std::ofstream(out) << exhibit_to_json(e, folder);
    Exhibit back = read_ok(out);
    back.source = e.source;
    EXPECT_EQ(back, e) << name;
  }
}

// Each bad fixture, the key its error must name and words of the problem. The message must be one line that
// starts with the file's path.
struct BadCase {
  const char* file;
  const char* key;
  const char* problem;
};

const BadCase kBadCases[] = {
    {"quality_wrong_type.json", "quality.coat_transmittance: ", "expected true or false, got a string \"yes\""},
    {"environment_missing_file.json", "environment.file: ", "no such file '../assets/nothing.exr'"},
    {"environment_intensity.json", "environment.intensity: ", "must be more than 0"},
    {"environment_no_file.json", "environment.file: ", "missing: \"gallery\", \"studio\" or an OpenEXR (.exr) path"},
    {"environment_wrong_type.json", "environment.file: ", "expected \"gallery\", \"studio\" or an OpenEXR"},
    {"environment_rotation.json", "environment.rotation: ", "400 is out of range [-360, 360]"},
    {"syntax.json", "", ":4:12: syntax error while parsing object - unexpected string literal"},  // the missing comma
    {"not_an_object.json", "", "an exhibit is a JSON object"},
    {"unknown_key_typo.json", "pieces[1].textur: ", "unknown key 'textur' (did you mean 'texture'?)"},
    {"unknown_key.json", "sound: ", "unknown key 'sound' (allowed: format, title, caption, pieces"},
    {"wrong_type.json", "camera.fov: ", "expected a number, got a string \"wide\""},
    {"out_of_range.json", "attract.turntable_speed: ", "500 is out of range [-90, 90]"},
    {"home_outside_limits.json", "camera.home.pitch: ", "80 is outside camera.pitch_limits [0, 60]"},
    {"missing_mesh.json", "pieces[0].mesh: ", "no such file '../assets/nothing.obj'"},
    {"missing_texture.json", "pieces[0].texture: ", "no such file '../assets/nothing.png'"},
    {"missing_brdf.json", "pieces[0].brdf: ", "no such file '../assets/gold.table'"},
    {"unknown_preset.json",
     "pieces[0].brdf: ", "unknown BRDF preset 'gold-metalic-paint' (did you mean 'gold-metallic-paint'?)"},
    {"over_budget.json", "pieces[0].texture: ",
     "'header_4096.png' (4096x4096, 85.3 MB with mipmaps) brings the textures to 85.3 MB, over kiosk.texture_budget_mb "
     "= 64"},
    // The same file twice counts once; the built-in pattern (1024², 5.3 MB) is what takes 85.3 MB over 88.
    {"over_budget_together.json",
     "pieces[2].texture: ", "the built-in pattern (1024x1024, 5.3 MB with mipmaps) brings the textures to 90.7 MB"},
    {"texture_too_wide.json",
     "pieces[0].texture: ", "'header_20000.png' is 20000x64, larger than the renderer's 16384"},
    {"not_an_image.json", "pieces[0].texture: ", "not_an_image.png: not a PNG or JPEG file"},
    {"wrong_version.json", "format: ", "\"urushi-exhibit 2\" is not a format this urushi reads (\"urushi-exhibit 1\")"},
    {"missing_format.json", "format: ", "missing"},
    {"shape_and_mesh.json", "pieces[0]: ", "give either 'shape' or 'mesh', not both"},
    {"bad_shape.json", "pieces[0].shape: ", "'bowel' is not one of bowl, box"},
    {"bad_chord.json", "kiosk.quit_chord: ", "needs at least two modifiers"},
    {"bad_tone.json", "tone_mapping: ", "'filmic' is not one of aces, reinhard, none"},
    {"bad_colour.json", "background: ", "expected a colour \"#rrggbb\" (sRGB) or [r, g, b] (linear), got \"#12345\""},
    {"no_pieces.json", "pieces: ", "expected an array of 1 to 64 pieces"},
    {"idle_before_resume.json", "attract.idle_timeout: ", "must be longer than attract.resume_delay (100 s)"},
    {"fractional_size.json", "kiosk.frame_size[0]: ", "expected a whole number, got a number 1280.5"},
    {"directional_position.json", "lights[0].position: ", "a directional light has a direction"},
    {"bad_samples.json", "quality.samples: ", "must be 1 or 4, got a number 2"},
    {"bad_quality_level.json", "quality.level: ", "'ultra' is not one of low, medium, high"},
    {"anisotropy_three.json", "quality.anisotropy: ", "must be 1, 2, 4, 8 or 16, got a number 3"},
    {"anisotropy_string.json", "quality.anisotropy: ", "must be 1, 2, 4, 8 or 16, got a string \"16\""},
    {"quality_unknown_key.json", "quality.anisotropic: ", "unknown key 'anisotropic' (did you mean 'anisotropy'?)"},
};

TEST(Parse, EveryBadFileGivesOneLineWithFileKeyAndProblem) {
  for (const BadCase& c : kBadCases) {
    const fs::path file = kFixtures / "bad" / c.file;
    ASSERT_TRUE(fs::exists(file)) << file;
    auto e = read_exhibit(file);
    ASSERT_FALSE(e.ok()) << c.file;
    const std::string& m = e.error().message;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind(file.string(), 0), 0u) << m;
    const std::string rest = m.substr(file.string().size());
    if (*c.key) {
      EXPECT_EQ(rest.rfind(std::string(": ") + c.key, 0), 0u) << c.file << ": " << m;
    }
    EXPECT_NE(m.find(c.problem), std::string::npos) << c.file << ": " << m;
  }
}

TEST(Parse, AQualityLevelIsAPresetThatItsKeysOverride) {
  const auto read = [](const std::string& quality) {
    auto e = parse_exhibit(
        R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}], "quality": )" + quality + "}", "q.json");
    EXPECT_TRUE(e.ok()) << (e.ok() ? "" : e.error().message);
    return e.ok() ? e->quality : Quality{};
  };
  EXPECT_EQ(Exhibit{}.quality, quality_preset(QualityLevel::kHigh));  // the default is the high level
  EXPECT_EQ(read(R"({"level": "low"})"), quality_preset(QualityLevel::kLow));
  EXPECT_EQ(read(R"({"level": "low"})").samples, 1);
  EXPECT_EQ(read(R"({"level": "low"})").anisotropy, 1);
  EXPECT_EQ(read(R"({"level": "high"})").samples, 4);
  EXPECT_EQ(read(R"({"level": "low", "anisotropy": 8})").anisotropy, 8);
  EXPECT_EQ(read(R"({"anisotropy": 2})").samples, 4);  // no level: the default's preset
  EXPECT_FALSE(read(R"({"adaptive": false})").adaptive);
  auto fps = parse_exhibit(
      R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}], "quality": {"target_fps": 500}})", "q.json");
  ASSERT_FALSE(fps.ok());
  EXPECT_NE(fps.error().message.find("quality.target_fps: 500 is out of range [10, 240]"), std::string::npos)
      << fps.error().message;
}

// quality.shadow_min_share (core/render/shadow_mask.h): 0.09 by default, a share read and written back, and a
// share outside [0, 0.5] or not a number refused in one line naming the key.
TEST(Parse, ShadowMinShareIsAShareOfTheLampsRadiance) {
  const auto parse = [](const std::string& share) {
    return parse_exhibit(
        R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}], "quality": {"shadow_min_share": )" + share +
            "}}",
        "q.json");
  };
  EXPECT_EQ(Exhibit{}.quality.shadow_min_share, 0.09f);
  auto good = parse("0.2");
  ASSERT_TRUE(good.ok()) << good.error().message;
  EXPECT_FLOAT_EQ(good->quality.shadow_min_share, 0.2f);
  auto back = parse_exhibit(exhibit_to_json(*good, "."), "q.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_FLOAT_EQ(back->quality.shadow_min_share, 0.2f);
  for (const auto& [share, problem] : {std::pair{"0.6", "quality.shadow_min_share: 0.6 is out of range [0, 0.5]"},
                                       std::pair{"-0.1", "quality.shadow_min_share: -0.1 is out of range [0, 0.5]"},
                                       std::pair{"\"some\"", "quality.shadow_min_share: "}}) {
    auto bad = parse(share);
    ASSERT_FALSE(bad.ok()) << share;
    EXPECT_EQ(bad.error().message.find('\n'), std::string::npos);
    EXPECT_EQ(bad.error().message.rfind("q.json: ", 0), 0u) << bad.error().message;
    EXPECT_NE(bad.error().message.find(problem), std::string::npos) << bad.error().message;
  }
}

TEST(Load, AMirrorIsAPieceWithAFlatFaceLookingUp) {
  const auto load = [](const std::string& pieces) {
    auto e = parse_exhibit(R"({"format": "urushi-exhibit 1", "pieces": )" + pieces + "}", "m.json");
    EXPECT_TRUE(e.ok()) << (e.ok() ? "" : e.error().message);
    return load_exhibit(*e);
  };
  auto tray = load(R"([{"shape": "cup"}, {"shape": "tray", "mirror": true, "position": [0, 0.01, 0]}])");
  ASSERT_TRUE(tray.ok()) << tray.error().message;
  EXPECT_FALSE(tray->pieces[0].mirror);
  ASSERT_TRUE(tray->pieces[1].mirror);
  EXPECT_NEAR(tray->pieces[1].mirror->offset, 0.015f, 1e-6f);  // the floor, 5 mm up, placed 1 cm up
  auto bowl = load(R"([{"shape": "bowl", "name": "wan", "mirror": true}])");
  ASSERT_FALSE(bowl.ok());
  EXPECT_EQ(bowl.error().message,
            "m.json: pieces[0].mirror: 'wan' has no flat face looking up to mirror the others in (its largest is 5 % "
            "of its surface; a mirror needs 20 %)");
}

// The room's light: a built-in by name, a file resolved against the exhibit's folder, its turn and intensity,
// each written back as read; a file sharing a built-in's name written as "./gallery".
TEST(Parse, EnvironmentIsABuiltinRoomOrAFileTurnedAndScaled) {
  const fs::path dir = kFixtures / "good";
  auto e = parse_exhibit(R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}],
    "environment": {"file": "studio", "rotation": -45, "intensity": 2.5}})",
                         dir / "x.json");
  ASSERT_TRUE(e.ok()) << e.error().message;
  EXPECT_EQ(e->environment.file, fs::path("studio"));
  EXPECT_EQ(e->environment.rotation_deg, -45.0f);
  EXPECT_EQ(e->environment.intensity, 2.5f);
  auto back = parse_exhibit(exhibit_to_json(*e, dir), dir / "x.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->environment, e->environment);
  auto quality = parse_exhibit(R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}],
    "quality": {"coat_transmittance": true}})",
                               dir / "x.json");
  ASSERT_TRUE(quality.ok()) << quality.error().message;
  EXPECT_TRUE(quality->quality.coat_transmittance);
  auto quality_back = parse_exhibit(exhibit_to_json(*quality, dir), dir / "x.json");
  ASSERT_TRUE(quality_back.ok());
  EXPECT_EQ(quality_back->quality, quality->quality);
  auto none = parse_exhibit(R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}]})", dir / "x.json");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->environment.file.empty());
  EXPECT_EQ(exhibit_to_json(*none, dir).find("environment"), std::string::npos);
  auto file = parse_exhibit(R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}],
    "environment": {"file": "../assets/makie.png"}})",
                            dir / "x.json");
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->environment.file, (kFixtures / "assets/makie.png").lexically_normal());
  EXPECT_EQ(file->environment.intensity, 1.0f);
  Exhibit named = *none;
  named.environment.file = dir / "gallery";
  EXPECT_NE(exhibit_to_json(named, dir).find("\"file\": \"./gallery\""), std::string::npos);
}

TEST(Parse, SyntaxErrorGivesLineAndColumn) {
  auto e = parse_exhibit("{\n  \"format\": \"urushi-exhibit 1\",\n  \"pieces\": [}\n", "x.json");
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().message.rfind("x.json:3:14: syntax error while parsing value", 0), 0u) << e.error().message;
}

TEST(Read, RefusesAFolderAndAnOversizedFileUnread) {
  const fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "exhibit" / "unread";
  fs::remove_all(dir);
  fs::create_directories(dir / "folder.json");
  EXPECT_EQ(read_exhibit(dir / "folder.json").error().message, (dir / "folder.json").string() + ": not a regular file");
  std::ofstream(dir / "big.json") << "{\"format\": \"urushi-exhibit 1\"}" << std::string(kMaxExhibitFileBytes, ' ');
  EXPECT_EQ(read_exhibit(dir / "big.json").error().message,
            (dir / "big.json").string() + ": too large for an exhibit file (1048606 bytes, at most 1048576)");
}

TEST(Parse, UnknownKeyFarFromAnyListsTheAllowedOnes) {
  auto e =
      parse_exhibit(R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}], "camera": {"zzz": 1}})", "x.json");
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(
      e.error().message,
      "x.json: camera.zzz: unknown key 'zzz' (allowed: fov, target, home, yaw_limits, pitch_limits, distance_limits)");
}

TEST(Parse, BudgetCountsMipChains) {
  EXPECT_EQ(texture_bytes(1, 1), 4u);
  EXPECT_EQ(texture_bytes(4, 2), 4u * (8 + 2 + 1));  // 4x2, 2x1, 1x1
  EXPECT_EQ(texture_bytes(1024, 1024), 5592404u);    // 4 · (4^11 − 1) / 3
  // The budget is inclusive: exactly at it passes, one megabyte less fails. 4096² with mips is 85.33 MB.
  const std::string head =
      R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl", "texture": "assets/header_4096.png"}], )";
  EXPECT_TRUE(parse_exhibit(head + R"("kiosk": {"texture_budget_mb": 86}})", kFixtures / "x.json").ok());
  EXPECT_FALSE(parse_exhibit(head + R"("kiosk": {"texture_budget_mb": 85}})", kFixtures / "x.json").ok());
}

// quality.anisotropy: every value EXT_texture_filter_anisotropic offers is read, written and read back.
TEST(Parse, QualityAnisotropyTakesThePowersOfTwoToSixteen) {
  const std::string head = R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}], )";
  // Without the key, the default level's (high: 16).
  EXPECT_EQ(parse_exhibit(head.substr(0, head.size() - 2) + "}", kFixtures / "x.json")->quality.anisotropy, 16);
  for (int n : {1, 2, 4, 8, 16}) {
    auto e = parse_exhibit(head + R"("quality": {"anisotropy": )" + std::to_string(n) + "}}", kFixtures / "x.json");
    ASSERT_TRUE(e.ok()) << e.error().message;
    EXPECT_EQ(e->quality.anisotropy, n);
    auto back = parse_exhibit(exhibit_to_json(*e, kFixtures), kFixtures / "x.json");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->quality, e->quality);
  }
  for (const char* bad : {"0", "32", "-4", "2.5", "true", "null"})
    EXPECT_FALSE(parse_exhibit(head + R"("quality": {"anisotropy": )" + bad + "}}", kFixtures / "x.json").ok()) << bad;
}

TEST(ImageHeader, SizesFromPngAndJpegHeaders) {
  EXPECT_EQ(*read_image_size(kFixtures / "assets/makie.png"), glm::ivec2(8, 8));
  EXPECT_EQ(*read_image_size(kFixtures / "assets/makie.jpg"), glm::ivec2(16, 16));  // has an EXIF segment first
  EXPECT_EQ(*read_image_size(kFixtures / "assets/header_20000.png"), glm::ivec2(20000, 64));
  EXPECT_EQ(*read_image_size(fs::path(URUSHI_FIXTURES) / "image/cmyk.jpg"), glm::ivec2(8, 8));
  auto truncated = read_image_size(fs::path(URUSHI_FIXTURES) / "image/truncated.png");
  EXPECT_TRUE(truncated.ok());  // the header is whole; decoding is what fails, at load time
  auto text = read_image_size(kFixtures / "assets/not_an_image.png");
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.error().message.find("not a PNG or JPEG file"), std::string::npos);
}

TEST(Load, ErrorsKeepTheExhibitsShape) {
  struct Case {
    const char* file;
    const char* key;
    const char* problem;
  } cases[] = {
      {"load_bad_mesh.json", "pieces[0].mesh: ", "bad_index.obj:6:"},
      {"load_not_a_brdf.json", "pieces[0].brdf: ", "not a BRDF file"},
  };
  for (const Case& c : cases) {
    const fs::path file = kFixtures / "bad" / c.file;
    const Exhibit e = read_ok(file);  // the file itself is fine: what it names is not
    auto loaded = load_exhibit(e);
    ASSERT_FALSE(loaded.ok()) << c.file;
    const std::string& m = loaded.error().message;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind(file.string() + ": " + c.key, 0), 0u) << m;
    EXPECT_NE(m.find(c.problem), std::string::npos) << m;
  }
}

TEST(Load, SharedFilesAreLoadedOnce) {
  const Exhibit e = read_ok(kFixtures / "good/full.json");
  auto loaded = load_exhibit(e);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  ASSERT_EQ(loaded->pieces.size(), 4u);
  const LoadedPiece& first = loaded->pieces[0];
  EXPECT_EQ(first.mesh->triangles.size(), 12u);
  EXPECT_EQ(first.texture->width(), 8);
  EXPECT_FALSE(first.builtin_texture);
  EXPECT_EQ(first.brdf->name(), "lafortune silver-metallic-paint");
  EXPECT_EQ(loaded->pieces[1].texture, nullptr);  // "none"
  EXPECT_FALSE(loaded->pieces[1].builtin_texture);
  EXPECT_TRUE(loaded->pieces[3].builtin_texture);  // "builtin" stays a flag
  EXPECT_EQ(loaded->pieces[3].texture, nullptr);
  // placement: scale 0.05, then x, y, z turns, then the move: the cube's corner lands where the matrix says.
  const glm::vec4 corner = first.model * glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  EXPECT_NEAR(glm::length(glm::vec3(corner) - glm::vec3(0.01f, 0.02f, -0.03f)), 0.05f * std::sqrt(0.75f), 1e-6f);
}

TEST(Load, PlacementTurnsXThenYThenZ) {
  Placement p;
  p.rotation_deg = {90.0f, 90.0f, 0.0f};
  p.position = {1.0f, 0.0f, 0.0f};
  p.scale = glm::vec3(2.0f);
  // +y, scaled to 2, turned 90° about x to +z·2, then 90° about y to +x·2, then moved by +x.
  const glm::vec4 q = placement_matrix(p) * glm::vec4(0, 1, 0, 1);
  EXPECT_NEAR(q.x, 3.0f, 1e-5f);
  EXPECT_NEAR(q.y, 0.0f, 1e-5f);
  EXPECT_NEAR(q.z, 0.0f, 1e-5f);
}

TEST(Builtin, AgreesWithExhibitsBuiltinJson) {
  Exhibit from_file = read_ok(kExhibits / "builtin.json");
  from_file.source.clear();
  EXPECT_EQ(from_file, builtin_exhibit());
  // If this fails after a change to builtin.cpp, the file to put in exhibits/builtin.json is here:
  const fs::path out = fs::path(URUSHI_TEST_OUTPUT) / "exhibit";
  fs::create_directories(out);
  std::ofstream(out / "builtin.json") << exhibit_to_json(builtin_exhibit(), kExhibits);
}

TEST(Builtin, IsTheBoxAndCupOnATrayInBlackRedAndGold) {
  const Exhibit e = builtin_exhibit();
  ASSERT_EQ(e.pieces.size(), 3u);
  EXPECT_EQ(e.pieces[0].shape, "tray");
  EXPECT_EQ(e.pieces[1].shape, "box");
  EXPECT_EQ(e.pieces[2].shape, "cup");
  EXPECT_EQ(e.pieces[1].texture, TextureKind::kBuiltin);
  EXPECT_EQ(e.pieces[1].brdf, "gold-metallic-paint");
  EXPECT_GT(e.pieces[0].urushi.r, 5.0f * e.pieces[0].urushi.g);  // a red tray
  // Room lights, so that a turning piece moves relative to them and the gold shifts colour.
  EXPECT_GE(std::count_if(e.lights.begin(), e.lights.end(),
                          [](const ExhibitLight& l) { return l.frame == ExhibitLight::Frame::kRoom; }),
            1);
  auto loaded = load_exhibit(e);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  // Box and cup stand on the tray's floor and within its rim, clear of each other.
  std::vector<Bounds> placed;
  for (const LoadedPiece& p : loaded->pieces) {
    Mesh m = *p.mesh;
    transform(m, p.model);
    placed.push_back(bounds(m));
  }
  const Bounds& tray = placed[0];
  for (int i : {1, 2}) {
    EXPECT_NEAR(placed[i].min.y, 0.005f, 1e-4f) << i;
    EXPECT_GT(placed[i].min.x, tray.min.x + 0.008f) << i;
    EXPECT_LT(placed[i].max.x, tray.max.x - 0.008f) << i;
    EXPECT_GT(placed[i].min.z, tray.min.z + 0.008f) << i;
    EXPECT_LT(placed[i].max.z, tray.max.z - 0.008f) << i;
  }
  EXPECT_LT(placed[1].max.x, placed[2].min.x);
}

// A piece's nashiji coat (issue 8): a file resolved against the exhibit's folder, or an inline object kept as
// its JSON; both written back as given; a wrong type or a missing file refused in one line.
TEST(Parse, NashijiCoatsAreAFileOrAnInlineObject) {
  auto e = read_exhibit(kExhibits / "nashiji_cup.json");
  ASSERT_TRUE(e.ok()) << e.error().message;
  ASSERT_EQ(e->pieces.size(), 2u);
  EXPECT_EQ(e->pieces[0].shape, "natsume");
  EXPECT_EQ(e->pieces[0].nashiji_file, (kExhibits / "assets" / "nashiji_coat.json").lexically_normal());
  EXPECT_TRUE(e->pieces[0].nashiji_inline.empty());
  EXPECT_TRUE(e->pieces[1].nashiji_file.empty());
  EXPECT_NE(e->pieces[1].nashiji_inline.find("\"urushi-nashiji 1\""), std::string::npos);
  auto back = parse_exhibit(exhibit_to_json(*e, kExhibits), kExhibits / "nashiji_cup.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->pieces, e->pieces);
  const std::string head = R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "natsume", "nashiji": )";
  auto wrong = parse_exhibit(head + "true}]}", kFixtures / "x.json");
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("pieces[0].nashiji: expected a nashiji coat file"), std::string::npos);
  auto missing = parse_exhibit(head + R"("no_coat.json"}]})", kFixtures / "x.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("pieces[0].nashiji: no such file 'no_coat.json'"), std::string::npos);
}

TEST(Exhibits, EveryExampleReadsAndLoads) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kExhibits)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    auto e = read_exhibit(entry.path());
    ASSERT_TRUE(e.ok()) << e.error().message;
    auto loaded = load_exhibit(*e);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    EXPECT_EQ(loaded->pieces.size(), e->pieces.size());
  }
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace urushi
