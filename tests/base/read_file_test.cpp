// core/base/read_file.h: the one capped whole-file read. Each refusal comes back as "<path>: <problem>" in the
// words the exhibit and nashiji readers have always used, the cap holds to the byte, and a pipe is refused
// before anything opens it (opening one for reading would block until a writer came).
#include "core/base/read_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/special_files.h"
#include "tests/support/test_folder.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string refusal(const fs::path& path, std::uintmax_t cap = 16) {
  auto text = read_input_text(path, cap, "a test file");
  return text ? "read" : text.error().message;
}

TEST(ReadInput, ReadsTheWholeFileUpToTheCap) {
  const fs::path dir = testing::fresh_test_folder("base/read_file");
  EXPECT_EQ(*read_input_text(write(dir / "a", "{\"a\": 1}\n"), 16, "a test file"), "{\"a\": 1}\n");
  EXPECT_EQ(*read_input_text(write(dir / "exact", std::string(16, 'x')), 16, "a test file"), std::string(16, 'x'));
  EXPECT_EQ(*read_input_text(write(dir / "empty", ""), 16, "a test file"), "");
  const auto bytes = read_input_bytes(dir / "a", kAnyFileSize, "a test file");
  ASSERT_TRUE(bytes) << bytes.error().message;
  EXPECT_EQ(bytes->size(), 9u);
}

TEST(ReadInput, RefusesWhatIsNoInputFileInPlainWords) {
  const fs::path dir = testing::fresh_test_folder("base/read_file");
  EXPECT_EQ(refusal(dir / "missing.json"), (dir / "missing.json").string() + ": no such file");
  EXPECT_EQ(refusal(dir / "missing" / "a.json"), (dir / "missing" / "a.json").string() + ": no such file");
  fs::create_directory(dir / "folder.json");
  EXPECT_EQ(refusal(dir / "folder.json"), (dir / "folder.json").string() + ": not a regular file");
  ASSERT_EQ(::mkfifo((dir / "pipe.json").c_str(), 0600), 0);
  EXPECT_EQ(refusal(dir / "pipe.json"), (dir / "pipe.json").string() + ": not a regular file");
  write(dir / "big.json", std::string(17, ' '));
  EXPECT_EQ(refusal(dir / "big.json"),
            (dir / "big.json").string() + ": too large for a test file (17 bytes, at most 16)");
}

TEST(ReadInput, AFileTheSystemRefusesSaysWhy) {
  if (::geteuid() == 0) GTEST_SKIP() << "root may read any file";
  const fs::path dir = testing::fresh_test_folder("base/read_file");
  write(dir / "secret.json", "{}");
  fs::permissions(dir / "secret.json", fs::perms::none);
  EXPECT_EQ(refusal(dir / "secret.json"), (dir / "secret.json").string() + ": cannot open: Permission denied");
  fs::permissions(dir / "secret.json", fs::perms::owner_all);
}

TEST(ReadInput, SymbolicLinksAreFollowed) {
  const fs::path dir = testing::fresh_test_folder("base/read_file");
  fs::create_symlink(write(dir / "target", "abc"), dir / "link");
  EXPECT_EQ(*read_input_text(dir / "link", 16, "a test file"), "abc");
  fs::create_symlink(dir / "nowhere", dir / "dangling");
  EXPECT_EQ(refusal(dir / "dangling"), (dir / "dangling").string() + ": no such file");
}

TEST(ReadInput, PrefixIsAtMostTheCount) {
  const fs::path dir = testing::fresh_test_folder("base/read_file");
  const auto head = read_input_prefix(write(dir / "a", "0123456789"), 4);
  ASSERT_TRUE(head) << head.error().message;
  EXPECT_EQ(head->size(), 4u);
  EXPECT_EQ(read_input_prefix(write(dir / "short", "01"), 4)->size(), 2u);
  EXPECT_EQ(read_input_prefix(dir / "none", 4).error().message, (dir / "none").string() + ": no such file");
}

TEST(ReadFile, NoChecksBeyondOpeningAndReading) {
  const fs::path dir = testing::fresh_test_folder("base/read_file");
  EXPECT_EQ(read_file(dir / "none").error().message,
            (dir / "none").string() + ": cannot open: No such file or directory");
  fs::create_directory(dir / "folder");
  EXPECT_EQ(read_file(dir / "folder").error().message, (dir / "folder").string() + ": not a regular file");
}

// The readers of responses, tables, MERL files and recordings (read_file) and the streaming ones (OBJ, a JPEG's
// EXIF: open_input_file) hung on a FIFO, waiting for a writer that never came (issue 20).
TEST(ReadFile, AFifoOrADeviceIsRefusedWithoutWaiting) {
  const fs::path dir = testing::fresh_test_folder("base/read_file");
  ASSERT_TRUE(testing::make_fifo(dir / "pipe"));
  EXPECT_EQ(read_file(dir / "pipe").error().message, (dir / "pipe").string() + ": not a regular file");
  EXPECT_EQ(open_input_file(dir / "pipe").error().message, (dir / "pipe").string() + ": not a regular file");
  fs::create_symlink(dir / "pipe", dir / "link-to-pipe");
  EXPECT_EQ(read_file(dir / "link-to-pipe").error().message, (dir / "link-to-pipe").string() + ": not a regular file");
  EXPECT_TRUE(testing::is_fifo(dir / "pipe"));
  if (!testing::make_null_device(dir / "null")) GTEST_SKIP() << "mknod needs root (CAP_MKNOD)";
  EXPECT_EQ(read_file(dir / "null").error().message, (dir / "null").string() + ": not a regular file");
  EXPECT_EQ(read_input_prefix(dir / "null", 4).error().message, (dir / "null").string() + ": not a regular file");
  EXPECT_TRUE(testing::is_char_device(dir / "null"));
}

TEST(ReadFile, OpenInputFileReadsARegularFile) {
  const fs::path dir = testing::fresh_test_folder("base/read_file");
  auto file = open_input_file(write(dir / "a", "xyz"));
  ASSERT_TRUE(file) << file.error().message;
  char text[4] = {};
  EXPECT_EQ(std::fread(text, 1, 3, file->get()), 3u);
  EXPECT_STREQ(text, "xyz");
}

}  // namespace
}  // namespace urushi
