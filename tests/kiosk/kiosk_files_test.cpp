// The kiosk's files that are not files and its honest exit (issue 20): a FIFO or a device as --replay, --record
// or a frame is refused in one line without waiting, the node is still a node afterwards, and a headless run
// whose frames do not reach the disk exits non-zero naming the frame, counting only the frames written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/special_files.h"
#include "tests/support/test_folder.h"
#include "tests/support/urushi_command.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  return testing::fresh_test_folder("kiosk_files");
}

// `timeout` so that a regression (a reader that waits on its FIFO) fails the test instead of hanging it.
testing::CommandResult kiosk(const std::string& args, const fs::path& folder, const std::string& before = "") {
  return testing::run_program(before + "timeout 20 " + URUSHI_KIOSK_BINARY, args, folder);
}

std::size_t entries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

const std::string kSmall = "--headless --frames 3 --size 64x36 ";

TEST(KioskFiles, AFifoOrADeviceToReplayIsRefused) {
  const fs::path d = scratch();
  ASSERT_TRUE(testing::make_fifo(d / "visitor.txt"));
  std::string args = kSmall + "--replay " + (d / "visitor.txt").string() + " --out " + (d / "frames").string();
  testing::expect_one_line_failure(kiosk(args, d), args, (d / "visitor.txt").string() + ": not a regular file",
                                   d / "frames");
  EXPECT_TRUE(testing::is_fifo(d / "visitor.txt"));
  if (!testing::make_null_device(d / "null")) GTEST_SKIP() << "mknod needs root (CAP_MKNOD)";
  args = kSmall + "--replay " + (d / "null").string() + " --out " + (d / "frames").string();
  testing::expect_one_line_failure(kiosk(args, d), args, (d / "null").string() + ": not a regular file", d / "frames");
  EXPECT_TRUE(testing::is_char_device(d / "null"));
}

TEST(KioskFiles, ARecordingIsNeverWrittenOverAFifoOrADevice) {
  const fs::path d = scratch();
  ASSERT_TRUE(testing::make_fifo(d / "recorded.txt"));
  std::string args = kSmall + "--record " + (d / "recorded.txt").string() + " --out " + (d / "frames").string();
  testing::expect_one_line_failure(kiosk(args, d), args,
                                   (d / "recorded.txt").string() + ": not a regular file, not replaced", d / "frames");
  EXPECT_TRUE(testing::is_fifo(d / "recorded.txt"));
  if (!testing::make_null_device(d / "null")) GTEST_SKIP() << "mknod needs root (CAP_MKNOD)";
  args = kSmall + "--record " + (d / "null").string() + " --out " + (d / "frames").string();
  testing::expect_one_line_failure(kiosk(args, d), args, (d / "null").string() + ": not a regular file, not replaced",
                                   d / "frames");
  EXPECT_TRUE(testing::is_char_device(d / "null"));
}

TEST(KioskFiles, AFifoOrADeviceAsTheFrameFolderIsRefused) {
  const fs::path d = scratch();
  ASSERT_TRUE(testing::make_fifo(d / "frames"));
  std::string args = kSmall + "--out " + (d / "frames").string();
  testing::expect_one_line_failure(kiosk(args, d), args, (d / "frames").string() + ": cannot create the output folder",
                                   d / "frames" / "frame_000000.png");
  EXPECT_TRUE(testing::is_fifo(d / "frames"));
  if (!testing::make_null_device(d / "null")) GTEST_SKIP() << "mknod needs root (CAP_MKNOD)";
  args = kSmall + "--out " + (d / "null").string();
  testing::expect_one_line_failure(kiosk(args, d), args, (d / "null").string() + ": cannot create the output folder",
                                   d / "null" / "frame_000000.png");
  EXPECT_TRUE(testing::is_char_device(d / "null"));
}

// A node where the third frame goes: the first two reach the disk, the third is refused and ends the run, and
// the node is left alone. The kiosk used to replace it with a PNG (a device node too) and say "wrote 3 frames".
TEST(KioskFiles, AFrameThatCannotBeWrittenEndsTheRunNamingIt) {
  const fs::path d = scratch();
  fs::create_directories(d / "frames");
  ASSERT_TRUE(testing::make_fifo(d / "frames" / "frame_000002.png"));
  const std::string args = kSmall + "--out " + (d / "frames").string();
  const auto r = kiosk(args, d);
  testing::expect_one_line_failure(
      r, args, (d / "frames" / "frame_000002.png").string() + ": not a regular file, not replaced", d / "none");
  EXPECT_EQ(r.err.find("wrote"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(d / "frames" / "frame_000001.png"));
  EXPECT_TRUE(testing::is_fifo(d / "frames" / "frame_000002.png"));
  EXPECT_EQ(entries(d / "frames"), 3u);  // two frames and the FIFO, no temporary
}

// As root a read-only folder takes writes all the same, so the folder is made unwritable the way that holds for
// root too: its path runs through a regular file.
TEST(KioskFiles, AFolderThatCannotBeMadeIsOneLine) {
  const fs::path d = scratch();
  std::ofstream(d / "plain") << "x";
  const std::string args = kSmall + "--out " + (d / "plain" / "frames").string();
  testing::expect_one_line_failure(kiosk(args, d), args, (d / "plain" / "frames").string(), d / "plain" / "frames");
}

// A full disk, as the kiosk meets it: every write fails with an error from the system. A file size limit below
// one frame fails the write() the same way (EFBIG): the kiosk ignores SIGXFSZ itself (run_catching), so the
// signal's default action, which would end it mid-frame, never comes.
TEST(KioskFiles, AFullDiskIsANonZeroExitAndNoFrameCounted) {
  const fs::path d = scratch();
  // 512 bytes (sh counts in blocks of 512), a fifth of a 160x90 frame; room enough for the one line on stderr.
  const std::string args = "--headless --frames 3 --size 160x90 --out " + (d / "frames").string();
  const auto r = kiosk(args, d, "ulimit -f 1; ");
  testing::expect_one_line_failure(
      r, args, (d / "frames" / "frame_000000.png").string() + ": cannot write file: File too large", d / "none");
  EXPECT_EQ(r.err.find("wrote"), std::string::npos) << r.err;
  EXPECT_EQ(entries(d / "frames"), 0u);
}

TEST(KioskFiles, TheCountIsOfTheFramesWritten) {
  const fs::path d = scratch();
  const auto r = kiosk(kSmall + "--out " + (d / "frames").string(), d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("wrote 3 frames to "), std::string::npos) << r.err;
  EXPECT_EQ(entries(d / "frames"), 3u);
}

}  // namespace
}  // namespace urushi
