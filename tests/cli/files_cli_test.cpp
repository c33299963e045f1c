// Files that are not files, through every path flag of `urushi` (issue 20). A FIFO or a device node given where
// a file is read is refused in one line without waiting for a writer; one given where a file is written is
// never replaced by a regular file. Either way the exit is non-zero, nothing is written, and the node is still
// the node it was. Outputs of several files appear whole or not at all. Each run is under `timeout`, so a
// reader that waits on its FIFO fails its test instead of hanging the suite.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/special_files.h"
#include "tests/support/test_folder.h"
#include "tests/support/urushi_command.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;

fs::path scratch() {
  return testing::fresh_test_folder("files_cli");
}

std::string fixture(const std::string& name) {
  return std::string(URUSHI_FIXTURES) + "/" + name;
}

CommandResult urushi(const std::string& args, const fs::path& folder) {
  return testing::run_program("timeout 60 " + std::string(URUSHI_BINARY), args, folder);
}

// `pattern` with every "{}" replaced by `path`.
std::string with(std::string pattern, const std::string& path) {
  for (std::size_t at; (at = pattern.find("{}")) != std::string::npos;) pattern.replace(at, 2, path);
  return pattern;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  return names;
}

// Where a node stands in for a file: a FIFO always, and a device node with the numbers of /dev/null when the
// test may make one.
struct Node {
  const char* kind;
  std::function<bool(const fs::path&)> make, still;
};

const std::vector<Node>& nodes() {
  static const std::vector<Node> all{{"fifo", testing::make_fifo, testing::is_fifo},
                                     {"device", testing::make_null_device, testing::is_char_device}};
  return all;
}

// Runs `pattern` (the node's path for "{}") with each kind of node at `dir`/`name`: a one-line failure that
// mentions the node's path and `problem`, no file at `output`, the node unchanged, and nothing else in `dir`
// but what was there before.
void expect_refused(const fs::path& dir, const std::string& name, const std::string& pattern,
                    const std::string& problem, const fs::path& output) {
  for (const Node& node : nodes()) {
    const fs::path at = dir / node.kind / name;
    fs::create_directories(at.parent_path());
    if (!node.make(at)) {
      std::printf("skipped for a %s: mknod needs root (CAP_MKNOD)\n", node.kind);
      continue;
    }
    const std::vector<std::string> before = names_in(at.parent_path());
    const std::string args = with(pattern, at.string());
    testing::expect_one_line_failure(urushi(args, dir), args, at.string() + ": " + problem, with(output, at.string()));
    EXPECT_TRUE(node.still(at)) << args;
    EXPECT_EQ(names_in(at.parent_path()), before) << args;
  }
}

void expect_unreadable(const fs::path& dir, const std::string& name, const std::string& pattern) {
  expect_refused(dir, name, pattern, "not a regular file", dir / "out.png");
}

void expect_not_replaced(const fs::path& dir, const std::string& name, const std::string& pattern) {
  expect_refused(dir, name, pattern, "not a regular file, not replaced", dir / "none");
}

const std::string kBracket = fixture("makie/bracket.json");

TEST(FilesCli, ImagesMeshesAndBrdfsAreReadOnlyFromRegularFiles) {
  const fs::path d = scratch();
  const std::string out = " --size 32x32 --out " + (d / "out.png").string();
  expect_unreadable(d, "cup.obj", "render --mesh {}" + out);
  expect_unreadable(d, "makie.png", "render --texture {}" + out);
  expect_unreadable(d, "gold.exr", "render --spheremap {}" + out);
  expect_unreadable(d, "gold.table", "spheremap --size 16 --brdf {} --out " + (d / "out.png").string());
  expect_unreadable(d, "photo.png", "hdr linearise --in {} --out " + (d / "out.png").string());
  expect_unreadable(
      d, "photo.exr",
      "makie --photo {} --urushi 1,0,0 --urushi 0,1,0 --urushi 0,0,1 --metal 1,1,1 --out " + (d / "out.png").string());
}

// The three that hung forever on a FIFO, and the shots a bracket names.
TEST(FilesCli, BracketsResponsesAndTheirShotsAreReadOnlyFromRegularFiles) {
  const fs::path d = scratch();
  const std::string out = (d / "out.png").string();
  expect_unreadable(d, "bracket.json", "hdr calibrate --bracket {} --out " + out);
  expect_unreadable(d, "bracket.json",
                    "hdr merge --bracket {} --response " + fixture("makie/truth_response.txt") + " --out " + out);
  expect_unreadable(d, "camera.response", "hdr merge --bracket " + kBracket + " --response {} --out " + out);
  expect_unreadable(d, "shot.jpg", "hdr calibrate --jpegs {}," + fixture("image/gradient.jpg") + " --out " + out);
  for (const Node& node : nodes()) {
    const fs::path folder = d / (std::string("shots-") + node.kind);
    fs::create_directories(folder);
    if (!node.make(folder / "shot.png")) continue;
    std::ofstream(folder / "bracket.json") << R"({"format": "urushi-bracket 1", "shots": [)"
                                           << R"({"file": "shot.png", "exposure_s": 0.01}, )"
                                           << R"({"file": "shot.png", "exposure_s": 0.02}]})";
    const std::string args = "hdr calibrate --bracket " + (folder / "bracket.json").string() + " --out " + out;
    testing::expect_one_line_failure(urushi(args, d), args, (folder / "shot.png").string() + ": not a regular file",
                                     out);
    EXPECT_TRUE(node.still(folder / "shot.png"));
  }
}

// An exhibit, and the meshes and textures it names; a nashiji coat, and its density maps.
TEST(FilesCli, ExhibitsCoatsAndWhatTheyNameAreReadOnlyFromRegularFiles) {
  const fs::path d = scratch();
  const std::string out = " --size 32x24 --spp 1 --out " + (d / "out.png").string();
  expect_unreadable(d, "hall.json", "trace --exhibit {}" + out);
  expect_unreadable(d, "lid.json", "nashiji --coat {}" + out);
  for (const Node& node : nodes()) {
    const fs::path folder = d / node.kind;
    fs::create_directories(folder);
    if (!node.make(folder / "cup.obj") || !node.make(folder / "makie.png")) continue;
    std::ofstream(folder / "mesh.json") << R"({"format": "urushi-exhibit 1", "pieces": [{"mesh": "cup.obj"}]})";
    std::ofstream(folder / "texture.json")
        << R"({"format": "urushi-exhibit 1", "pieces": [{"shape": "bowl", "texture": "makie.png"}]})";
    // The exhibit and coat readers look at the files they name while they read them, in their own words.
    for (const auto& [exhibit, named] : {std::pair{"mesh.json", "cup.obj"}, {"texture.json", "makie.png"}}) {
      const std::string args = "trace --exhibit " + (folder / exhibit).string() + out;
      const CommandResult r = urushi(args, d);
      testing::expect_one_line_failure(r, args, "is not a regular file", d / "out.png");
      EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    }
    EXPECT_TRUE(node.still(folder / "cup.obj") && node.still(folder / "makie.png"));
    // The built-in lid's description names its density map and motif beside it.
    ASSERT_EQ(urushi("nashiji --write-coat " + (folder / "coat.json").string(), d).exit_code, 0);
    for (const char* picture : {"coat-density-0.png", "coat-motif.png"}) {
      fs::remove(folder / picture);
      ASSERT_TRUE(node.make(folder / picture));
      const std::string args = "nashiji --coat " + (folder / "coat.json").string() + out;
      const CommandResult r = urushi(args, d);
      testing::expect_one_line_failure(r, args, "is not a regular file", d / "out.png");
      EXPECT_NE(r.err.find(picture), std::string::npos) << r.err;
      EXPECT_TRUE(node.still(folder / picture));
    }
  }
}

TEST(FilesCli, NoWriterReplacesAFifoOrADevice) {
  const fs::path d = scratch();
  expect_not_replaced(d, "bowl.png", "render --size 16x16 --out {}");
  expect_not_replaced(d, "gold.exr", "spheremap --size 16 --out {}");
  expect_not_replaced(d, "map.png",
                      "spheremap --fast --size 16 --mesh-overlay " + (d / "overlay.png").string() + " --out {}");
  EXPECT_FALSE(fs::exists(d / "overlay.png"));
  expect_not_replaced(d, "mesh.png", "spheremap --fast --size 16 --mesh-overlay {} --out " + (d / "map.exr").string());
  EXPECT_FALSE(fs::exists(d / "map.exr"));
  expect_not_replaced(d, "gold.table", "brdf tabulate --brdf gold-metallic-paint --budget 200 --out {}");
  const std::string report = "brdf report --brdf gold-metallic-paint --budgets 200";
  expect_not_replaced(d, "report.csv", report + " --csv {}");
  expect_not_replaced(d, "plot.png", report + " --csv " + (d / "report.csv").string() + " --plot {}");
  EXPECT_FALSE(fs::exists(d / "report.csv"));
  expect_not_replaced(d, "camera.response", "hdr calibrate --bracket " + kBracket + " --samples 50 --out {}");
  const std::string merge = "hdr merge --bracket " + kBracket + " --response " + fixture("makie/truth_response.txt");
  expect_not_replaced(d, "item.exr", merge + " --out {}");
  expect_not_replaced(d, "mask.png", merge + " --out " + (d / "item.exr").string() + " --mask {}");
  EXPECT_FALSE(fs::exists(d / "item.exr"));
  expect_not_replaced(d, "photo.exr", "hdr linearise --in " + fixture("makie/shot_4.png") + " --out {}");
  const std::string makie = "makie --photo " + fixture("makie/truth_radiance.exr") +
                            " --urushi 1,0,0 --urushi 0,1,0 --urushi 0,0,1 --metal 1,1,1";
  expect_not_replaced(d, "makie.png", makie + " --out {}");
  expect_not_replaced(d, "check.png", makie + " --out " + (d / "makie.png").string() + " --preview {}");
  expect_not_replaced(d, "makie.exr", makie + " --out " + (d / "makie.png").string() + " --exr {}");
  EXPECT_FALSE(fs::exists(d / "makie.png"));
  expect_not_replaced(d, "truth.png", "trace --exhibit builtin --size 32x24 --spp 1 --out {}");
  expect_not_replaced(d, "lid.png", "nashiji --size 32x24 --spp 1 --out {}");
  expect_not_replaced(d, "lid.json", "nashiji --write-coat {}");
}

// `nashiji --write-coat DIR` used to fail only at the description, leaving DIR-motif.png and DIR-density-0.png.
TEST(FilesCli, ACoatThatCannotBeWrittenLeavesNoPictures) {
  const fs::path d = scratch(), out = d / "out";
  fs::create_directories(out / "lid.json");
  const std::string args = "nashiji --write-coat " + (out / "lid.json").string();
  testing::expect_one_line_failure(urushi(args, d), args,
                                   (out / "lid.json").string() + ": not a regular file, not replaced", d / "none");
  EXPECT_EQ(names_in(out), (std::vector<std::string>{"lid.json"}));
  EXPECT_TRUE(fs::is_empty(out / "lid.json"));
}

// A picture of the coat that cannot be written, after the motif was: neither the motif nor the description
// appears (the description is looked at first, the pictures only as the set writes them).
TEST(FilesCli, ACoatWhosePictureCannotBeWrittenLeavesNothing) {
  const fs::path d = scratch(), out = d / "out";
  fs::create_directories(out);
  ASSERT_TRUE(testing::make_fifo(out / "lid-density-0.png"));
  const std::string args = "nashiji --write-coat " + (out / "lid.json").string();
  testing::expect_one_line_failure(urushi(args, d), args,
                                   (out / "lid-density-0.png").string() + ": not a regular file, not replaced",
                                   out / "lid.json");
  EXPECT_EQ(names_in(out), (std::vector<std::string>{"lid-density-0.png"}));
  EXPECT_TRUE(testing::is_fifo(out / "lid-density-0.png"));
}

// One picture of a stereo set that cannot be written: none of the three appears.
TEST(FilesCli, AStereoSetIsWrittenWholeOrNotAtAll) {
  const fs::path d = scratch(), out = d / "out";
  fs::create_directories(out);
  ASSERT_TRUE(testing::make_fifo(out / "lid-cross.png"));
  const std::string args = "nashiji --size 32x24 --spp 1 --stereo all --out " + (out / "lid.png").string();
  testing::expect_one_line_failure(urushi(args, d), args,
                                   (out / "lid-cross.png").string() + ": not a regular file, not replaced",
                                   out / "lid-parallel.png");
  EXPECT_EQ(names_in(out), (std::vector<std::string>{"lid-cross.png"}));
  EXPECT_TRUE(testing::is_fifo(out / "lid-cross.png"));
}

// fidelity --out DIR writes five files; one that cannot be leaves none.
TEST(FilesCli, AFidelityFolderIsWrittenWholeOrNotAtAll) {
  const fs::path d = scratch();
  const std::string fast = "fidelity --exhibit builtin --size 32x32 --spp 1 --out ";
  fs::create_directory(d / "fid");
  ASSERT_TRUE(testing::make_fifo(d / "fid" / "fidelity.json"));
  std::string args = fast + (d / "fid").string();
  testing::expect_one_line_failure(urushi(args, d), args,
                                   (d / "fid" / "fidelity.json").string() + ": not a regular file, not replaced",
                                   d / "fid" / "kiosk.png");
  EXPECT_EQ(names_in(d / "fid"), (std::vector<std::string>{"fidelity.json"}));
  EXPECT_TRUE(testing::is_fifo(d / "fid" / "fidelity.json"));
  args = fast + (d / "made" / "fid").string();
  const CommandResult r = urushi(args, d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(names_in(d / "made" / "fid").size(), 5u);
}

}  // namespace
}  // namespace urushi
