// The kiosk (kiosk/kiosk): `urushi-kiosk` run headless as a user or a test would run it — the built-in exhibit
// against its golden frame, recorded input replayed, a bad exhibit.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <utility>

#include "core/image/compare.h"
#include "core/image/png.h"
#include "core/interaction/recording.h"
#include "tests/support/test_folder.h"
#include "tests/support/urushi_command.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  return testing::fresh_test_folder("kiosk");
}

testing::CommandResult kiosk(const std::string& args, const fs::path& folder) {
  return testing::run_program(URUSHI_KIOSK_BINARY, args, folder);
}

TEST(KioskCli, BuiltinExhibitMatchesItsGoldenFrame) {
  const fs::path d = scratch();
  const auto r = kiosk("--headless --frames 2 --size 640x360 --out " + (d / "frames").string(), d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "frames" / "frame_000001.png"));
  EXPECT_FALSE(fs::exists(d / "frames" / "frame_000002.png"));
  auto frame = read_png(d / "frames" / "frame_000000.png");
  auto golden = read_png(fs::path(URUSHI_FIXTURES) / "kiosk" / "builtin-640x360.png");
  ASSERT_TRUE(frame.ok() && golden.ok());
  // The same code renders the same bits on one machine; another CPU's libm may move a code here and there.
  const ImageDiff diff = compare(*frame, *golden, 2);
  EXPECT_GE(diff.fraction_within, 0.995) << diff.summary();
  if (diff.fraction_within < 0.995) (void)write_png(d / "diff.png", diff_image(*frame, *golden, 2));
}

TEST(KioskCli, ReplayedInputIsRecordedBackAndMovesThePiece) {
  const fs::path d = scratch();
  const fs::path visitor = fs::path(URUSHI_FIXTURES) / "interaction" / "visitor.txt";
  const fs::path recorded = d / "recorded.txt";
  const auto r = kiosk("--headless --frames 60 --fps 5 --size 160x90 --replay " + visitor.string() + " --record " +
                           recorded.string() + " --out " + (d / "frames").string(),
                       d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto original = read_recording(visitor);
  auto back = read_recording(recorded);
  ASSERT_TRUE(original.ok() && back.ok()) << (back.ok() ? "" : back.error().message);
  // 60 frames at 5 fps cover the first 11.8 s of the recording: the events up to then, in order, unchanged.
  std::size_t expected = 0;
  while (expected < original->size() && (*original)[expected].time_s <= 59 / 5.0) ++expected;
  ASSERT_EQ(back->size(), expected);
  for (std::size_t i = 0; i < expected; ++i) EXPECT_EQ(format_event((*back)[i]), format_event((*original)[i])) << i;
  // Without the input, the last frame shows the piece elsewhere.
  const auto idle = kiosk("--headless --frames 60 --fps 5 --size 160x90 --out " + (d / "idle").string(), d);
  ASSERT_EQ(idle.exit_code, 0) << idle.err;
  auto a = read_png(d / "frames" / "frame_000059.png"), b = read_png(d / "idle" / "frame_000059.png");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT(compare(*a, *b, 2).fraction_within, 0.95);
}

// The nashiji lid: a fast pass first, then the refinement band by band, then a picture that stands.
TEST(KioskCli, NashijiRefinesWhileStillAndShowsStereoSideBySide) {
  const fs::path d = scratch();
  // 160x120: the fast pass is frame 0, one sample per pixel takes frames 1–2, 16 samples frames 3–42.
  const auto r = kiosk("--nashiji --headless --frames 46 --size 160x120 --out " + (d / "mono").string(), d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto fast = read_png(d / "mono" / "frame_000000.png"), half = read_png(d / "mono" / "frame_000020.png");
  auto done = read_png(d / "mono" / "frame_000044.png"), last = read_png(d / "mono" / "frame_000045.png");
  ASSERT_TRUE(fast.ok() && half.ok() && done.ok() && last.ok());
  EXPECT_EQ(compare(*done, *last, 0).pixels_over, 0) << "a refined picture stands";
  EXPECT_GT(compare(*fast, *done, 0).pixels_over, 1000) << "the fast pass is coarser than the refined picture";
  // Half way through, the rows refined so far are final and the rest are not yet.
  long final_rows = 0;
  for (int y = 0; y < 120; ++y) {
    bool same = true;
    for (int x = 0; x < 160 && same; ++x) same = half->at(x, y) == done->at(x, y);
    final_rows += same;
  }
  EXPECT_GT(final_rows, 30);
  EXPECT_LT(final_rows, 110);

  const auto stereo =
      kiosk("--nashiji --stereo side-by-side --headless --frames 3 --size 160x120 --out " + (d / "stereo").string(), d);
  ASSERT_EQ(stereo.exit_code, 0) << stereo.err;
  auto pair = read_png(d / "stereo" / "frame_000002.png");
  ASSERT_TRUE(pair.ok());
  long differ = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 80; ++x) differ += pair->at(x, y) != pair->at(80 + x, y);
  EXPECT_GT(differ, 500) << "the two eyes see the flakes differently";
  const auto bad = kiosk("--stereo side-by-side --headless --frames 1", d);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--stereo needs --nashiji"), std::string::npos) << bad.err;
}

// --nashiji with an exhibit: its coated pieces, progressively refined; a bad coat is one line and no frames.
TEST(KioskCli, NashijiShowsAnExhibitsNashijiPieces) {
  const fs::path d = scratch();
  const fs::path exhibit = fs::path(URUSHI_FIXTURES).parent_path() / "exhibits" / "nashiji_cup.json";
  const auto r =
      kiosk(exhibit.string() + " --nashiji --headless --frames 3 --size 96x64 --out " + (d / "frames").string(), d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto fast = read_png(d / "frames" / "frame_000000.png"), next = read_png(d / "frames" / "frame_000002.png");
  ASSERT_TRUE(fast.ok() && next.ok());
  EXPECT_GT(compare(*fast, *next, 0).pixels_over, 50) << "refined after the fast pass";
  std::ofstream(d / "bad.json")
      << R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "natsume", "nashiji": {"format": "urushi-nashiji 1", "layers": [{"thickness": -1}]}}]})";
  const auto bad =
      kiosk((d / "bad.json").string() + " --nashiji --headless --frames 2 --out " + (d / "bad").string(), d);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("pieces[0].nashiji.layers[0].thickness"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(fs::exists(d / "bad" / "frame_000000.png"));
}

TEST(KioskCli, BadExhibitIsOneLineAndNoFrames) {
  const fs::path d = scratch();
  const fs::path bad = fs::path(URUSHI_FIXTURES) / "exhibit" / "bad" / "syntax.json";
  const auto r = kiosk(bad.string() + " --headless --frames 3 --out " + (d / "frames").string(), d);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("syntax.json"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(d / "frames" / "frame_000000.png"));
  const auto unknown = kiosk("--headless --speed 3", d);
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.err.find("--speed"), std::string::npos) << unknown.err;
}

// Exhibits that once killed the kiosk or went through silently (issue 20): 100,000 levels of [ (a stack overflow
// printing the value), a number beyond double's range (an uncaught exception), a key given twice (one value
// dropped without a word) and a key with a line break and an ESC (a message over two lines that recoloured the
// terminal). Each is now one line naming the file and the problem, exit status 1, and no frame.
TEST(KioskCli, HostileExhibitsAreOneLineAndNoFrames) {
  const fs::path d = scratch(), hostile = fs::path(URUSHI_FIXTURES) / "hostile";
  std::ofstream(d / "deep.json") << "{\"format\": \"urushi-exhibit 1\", \"x\": " + std::string(100000, '[') + "}";
  const std::pair<fs::path, std::string> cases[] = {
      {d / "deep.json", "deep.json:1:100: nested deeper than 64 levels of [ ] and { }"},
      {hostile / "exhibit-number-beyond-double.json", ": number overflow parsing '1e400'"},
      {hostile / "exhibit-duplicate-key.json", ":1:76: key \"title\" appears twice in one object"},
      {hostile / "exhibit-key-with-controls.json",
       ": [\"ti\\ntle\\x1b[31mX\"]: unknown key 'ti\\ntle\\x1b[31mX' (allowed: format, title,"}};
  for (const auto& [file, problem] : cases) {
    SCOPED_TRACE(file.string());
    const auto r = kiosk(file.string() + " --headless --frames 2 --out " + (d / "frames").string(), d);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err.rfind(file.string() + ":", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "frames" / "frame_000000.png"));
  }
}

// An environment that cannot light the room (issue 21): the EXR's own one line, naming it and the problem, and
// no frame — at start-up headless there is no picture to put the error card over, as for any broken exhibit.
TEST(KioskCli, ABadEnvironmentIsOneLineNamingItsFileAndNoFrames) {
  const fs::path d = scratch(), hostile = fs::path(URUSHI_FIXTURES) / "hostile";
  const std::pair<const char*, std::string> cases[] = {
      {"env-nan.exr", ": radiance is not a finite number at pixel (7, 3) (NaN or infinity)"},
      {"env-infinity.exr", ": radiance is not a finite number at pixel (20, 9)"},
      {"env-square.exr", ": an environment must be 2:1 (latitude-longitude), this is 16x16"},
      {"env-truncated.exr", "truncated"}};
  for (const auto& [name, problem] : cases) {
    SCOPED_TRACE(name);
    const fs::path env = hostile / name, exhibit = d / "room.json";
    std::ofstream(exhibit) << R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl"}],
      "environment": {"file": ")" +
                                  env.string() + R"("}})";
    const auto r = kiosk(exhibit.string() + " --headless --frames 2 --out " + (d / "frames").string(), d);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err.rfind(env.string(), 0), 0u) << r.err;
    EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(d / "frames" / "frame_000000.png"));
  }
}

// A texture the budget admits (kiosk.texture_budget_mb raised) but the machine cannot hold: std::bad_alloc while
// the stage is made was an abort; it is now the file's one line (headless) or the error card (in a window).
// The machine is made small by ulimit -v rather than the texture large, so the test stays quick.
TEST(KioskCli, AStageThatRunsOutOfMemoryIsOneLineNotAnAbort) {
  const fs::path d = scratch();
  ASSERT_TRUE(write_png(d / "big.png", ImageRgba8(4096, 4096, Rgba8{90, 40, 20, 255})).ok());
  const fs::path exhibit = d / "big.json";
  std::ofstream(exhibit) << R"({"format": "urushi-exhibit 1", "kiosk": {"texture_budget_mb": 4096},
    "pieces": [{"shape": "bowl", "texture": "big.png"}]})";
  const std::string limited = "ulimit -v 300000; MALLOC_ARENA_MAX=1 " + std::string(URUSHI_KIOSK_BINARY);
  const auto r = testing::run_program(
      limited, exhibit.string() + " --headless --frames 1 --threads 1 --out " + (d / "frames").string(), d);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err, exhibit.string() + ": not enough memory (std::bad_alloc)\n");
  EXPECT_FALSE(fs::exists(d / "frames" / "frame_000000.png"));
}

// The kiosk's --size against its frame buffers' memory, raised or lowered by --memory-budget-mb: counted at 4
// samples (152 bytes a pixel), what the default level draws, so a budget that fits only one sample refuses.
TEST(KioskCli, ASizeOverTheMemoryBudgetIsOneLineAndNoFrames) {
  const fs::path d = scratch();
  const auto r =
      kiosk("--headless --frames 1 --size 1024x1024 --memory-budget-mb 64 --out " + (d / "frames").string(), d);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "urushi-kiosk: an output of 1024x1024 needs 152 MB, over the budget of 64 MB (--memory-budget-mb "
            "raises it)\n");
  EXPECT_FALSE(fs::exists(d / "frames" / "frame_000000.png"));
  const auto fits =
      kiosk("--headless --frames 1 --size 1024x1024 --memory-budget-mb 152 --out " + (d / "frames").string(), d);
  EXPECT_EQ(fits.exit_code, 0) << fits.err;
  EXPECT_TRUE(fs::exists(d / "frames" / "frame_000000.png"));
}

TEST(KioskCli, AQualityLevelIsOneOfThreeAndTheBenchmarkSaysWhichItDrew) {
  const fs::path d = scratch();
  const auto bad = kiosk("--headless --frames 1 --quality ultra --out " + (d / "frames").string(), d);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err, "urushi-kiosk: --quality expects low, medium or high, got 'ultra'\n");
  EXPECT_FALSE(fs::exists(d / "frames"));
  const auto low = kiosk("--benchmark --frames 1 --size 160x90 --quality low --threads 1", d);
  ASSERT_EQ(low.exit_code, 0) << low.err;
  EXPECT_NE(low.out.find("samples 1, anisotropy 1, shadows off, coat transmittance off, reflections off\n"),
            std::string::npos)
      << low.out;
  const auto high = kiosk("--benchmark --frames 1 --size 160x90 --threads 1", d);  // the default level
  ASSERT_EQ(high.exit_code, 0) << high.err;
  EXPECT_NE(high.out.find(
                "samples 4, anisotropy 16, shadows every light 512 above 9 %, coat transmittance on, reflections on\n"),
            std::string::npos)
      << high.out;
}

TEST(KioskCli, WithoutADisplayFallsBackToHeadlessFrames) {
  const fs::path d = scratch();
  const std::string command = "env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(URUSHI_KIOSK_BINARY) +
                              " --frames 2 --size 160x90 --out " + (d / "fallback").string() + " 2>" +
                              (d / "err.txt").string();
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << testing::slurp(d / "err.txt");
  const std::string err = testing::slurp(d / "err.txt");
  EXPECT_NE(err.find("no display"), std::string::npos) << err;
  EXPECT_NE(err.find("instead"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(d / "fallback" / "frame_000001.png"));
}

}  // namespace
}  // namespace urushi
