// The headless presenter: numbered PNG frames that read back as the frames presented (made opaque), its fixed
// size, no input, and never a half-written or misnumbered file when a frame is refused or a write fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/image/png.h"
#include "platform/present/presenter.h"

namespace urushi {
namespace {

std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path folder = std::filesystem::path(URUSHI_TEST_OUTPUT) / "platform" / name;
  std::filesystem::remove_all(folder);
  return folder;
}

std::set<std::string> names_in(const std::filesystem::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) names.insert(entry.path().filename());
  return names;
}

ImageRgba8 test_frame(int width, int height, int seed) {
  ImageRgba8 frame(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      frame.at(x, y) = {std::uint8_t(x * 7 + seed), std::uint8_t(y * 5 + 3 * seed), std::uint8_t(x ^ y),
                        std::uint8_t(x * 13 + y)};  // alpha varies: it is data, and must not reach the PNG
  return frame;
}

void expect_one_line(const Error& error) {
  EXPECT_FALSE(error.message.empty());
  EXPECT_EQ(error.message.find('\n'), std::string::npos) << error.message;
}

TEST(Headless, WritesNumberedOpaqueFramesAndReportsNoInput) {
  const auto folder = fresh_folder("numbered") / "nested";  // the folder is created, parents too
  auto presenter = open_headless_presenter(folder, {64, 48});
  ASSERT_TRUE(presenter.ok()) << presenter.error().message;
  Presenter& headless = **presenter;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(headless.size(), glm::ivec2(64, 48));
    ASSERT_TRUE(headless.present(test_frame(64, 48, i)).ok());
    EXPECT_TRUE(headless.poll(i).empty());
  }
  EXPECT_EQ(names_in(folder), (std::set<std::string>{"frame_000000.png", "frame_000001.png", "frame_000002.png"}));
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", i);
    const auto written = read_png(folder / name);
    ASSERT_TRUE(written.ok()) << written.error().message;
    EXPECT_TRUE(*written == opaque(test_frame(64, 48, i))) << name;
  }
}

TEST(Headless, AFrameOfAnotherSizeIsRefusedAndLeavesNoGap) {
  const auto folder = fresh_folder("wrong_size");
  auto presenter = open_headless_presenter(folder, {32, 16});
  ASSERT_TRUE(presenter.ok());
  const Status refused = (*presenter)->present(test_frame(16, 32, 0));
  ASSERT_FALSE(refused.ok());
  expect_one_line(refused.error());
  EXPECT_NE(refused.error().message.find("frame_000000.png"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("16x32"), std::string::npos) << refused.error().message;
  EXPECT_TRUE(names_in(folder).empty());
  ASSERT_TRUE((*presenter)->present(test_frame(32, 16, 1)).ok());
  EXPECT_EQ(names_in(folder), std::set<std::string>{"frame_000000.png"});
}

TEST(Headless, AFailedWriteLeavesNoHalfWrittenFileAndTheNumberIsRetried) {
  const auto folder = fresh_folder("failed_write");
  auto presenter = open_headless_presenter(folder, {20, 10});
  ASSERT_TRUE(presenter.ok());
  ASSERT_TRUE((*presenter)->present(test_frame(20, 10, 0)).ok());
  // A folder squatting on the next frame's name: the rename onto it fails (even as root, unlike permissions).
  std::filesystem::create_directory(folder / "frame_000001.png");
  std::filesystem::create_directory(folder / "frame_000001.png" / "occupied");
  const Status failed = (*presenter)->present(test_frame(20, 10, 1));
  ASSERT_FALSE(failed.ok());
  expect_one_line(failed.error());
  EXPECT_NE(failed.error().message.find("frame_000001.png"), std::string::npos) << failed.error().message;
  EXPECT_EQ(names_in(folder), (std::set<std::string>{"frame_000000.png", "frame_000001.png"}))
      << "a temporary was left behind";
  std::filesystem::remove_all(folder / "frame_000001.png");
  ASSERT_TRUE((*presenter)->present(test_frame(20, 10, 2)).ok());
  const auto retried = read_png(folder / "frame_000001.png");
  ASSERT_TRUE(retried.ok());
  EXPECT_TRUE(*retried == opaque(test_frame(20, 10, 2)));
}

TEST(Headless, BadFolderOrSizeIsOneLine) {
  const auto folder = fresh_folder("bad");
  std::filesystem::create_directories(folder);
  {
    std::FILE* file = std::fopen((folder / "a_file").c_str(), "w");
    ASSERT_TRUE(file);
    std::fclose(file);
  }
  const auto through_file = open_headless_presenter(folder / "a_file" / "frames", {8, 8});
  ASSERT_FALSE(through_file.ok());
  expect_one_line(through_file.error());
  EXPECT_NE(through_file.error().message.find("a_file"), std::string::npos) << through_file.error().message;
  const auto not_a_folder = open_headless_presenter(folder / "a_file", {8, 8});
  ASSERT_FALSE(not_a_folder.ok());
  expect_one_line(not_a_folder.error());
  const auto empty = open_headless_presenter(folder / "frames", {0, 8});
  ASSERT_FALSE(empty.ok());
  expect_one_line(empty.error());
}

}  // namespace
}  // namespace urushi
