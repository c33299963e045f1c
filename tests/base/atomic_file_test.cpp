// core/base/atomic_file.h: only a regular file is ever replaced. Every atomic writer used to rename its
// temporary over whatever stood at the destination, so a device node or a FIFO given as an output became a
// regular file (issue 20); now each is refused before the temporary exists and is still itself afterwards. A
// symbolic link leads to the file it names, and a set of files appears whole or not at all.
#include "core/base/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/base/read_file.h"
#include "tests/support/special_files.h"
#include "tests/support/test_folder.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

std::vector<std::byte> bytes(const std::string& text) {
  const auto* first = reinterpret_cast<const std::byte*>(text.data());
  return {first, first + text.size()};
}

std::string text_of(const fs::path& path) {
  auto read = read_file(path);
  return read ? std::string(reinterpret_cast<const char*>(read->data()), read->size()) : read.error().message;
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

std::string refusal(const fs::path& path) {
  Status s = write_file_atomically(path, bytes("new"));
  return s ? "written" : s.error().message;
}

TEST(AtomicFile, AFifoIsNotReplaced) {
  const fs::path dir = testing::fresh_test_folder("base/atomic_file");
  ASSERT_TRUE(testing::make_fifo(dir / "out.png"));
  EXPECT_EQ(refusal(dir / "out.png"), (dir / "out.png").string() + ": not a regular file, not replaced");
  EXPECT_TRUE(testing::is_fifo(dir / "out.png"));
  EXPECT_EQ(entries(dir), 1u);  // no temporary beside it
}

TEST(AtomicFile, ADeviceNodeIsNotReplaced) {
  const fs::path dir = testing::fresh_test_folder("base/atomic_file");
  if (!testing::make_null_device(dir / "null")) GTEST_SKIP() << "mknod needs root (CAP_MKNOD)";
  EXPECT_EQ(refusal(dir / "null"), (dir / "null").string() + ": not a regular file, not replaced");
  EXPECT_TRUE(testing::is_char_device(dir / "null"));
  fs::create_symlink(dir / "null", dir / "link");
  EXPECT_EQ(refusal(dir / "link"), (dir / "link").string() + ": not a regular file, not replaced");
  EXPECT_TRUE(testing::is_char_device(dir / "null"));
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_EQ(entries(dir), 2u);
}

TEST(AtomicFile, AFolderIsNotReplaced) {
  const fs::path dir = testing::fresh_test_folder("base/atomic_file");
  fs::create_directory(dir / "out.exr");
  EXPECT_EQ(refusal(dir / "out.exr"), (dir / "out.exr").string() + ": not a regular file, not replaced");
  EXPECT_TRUE(fs::is_directory(dir / "out.exr"));
  EXPECT_EQ(entries(dir), 1u);
}

// As the shell's `>`: the file at the end of the link is replaced and the link stays, also through a chain of
// relative links and for a link to nothing yet.
TEST(AtomicFile, ALinkLeadsToTheFileItNames) {
  const fs::path dir = testing::fresh_test_folder("base/atomic_file");
  fs::create_directory(dir / "real");
  std::ofstream(dir / "real" / "out.txt") << "old";
  fs::create_symlink("real/out.txt", dir / "first");
  fs::create_symlink("first", dir / "second");
  ASSERT_TRUE(write_file_atomically(dir / "second", bytes("new")));
  EXPECT_EQ(text_of(dir / "real" / "out.txt"), "new");
  EXPECT_TRUE(fs::is_symlink(dir / "first"));
  EXPECT_TRUE(fs::is_symlink(dir / "second"));
  EXPECT_EQ(entries(dir / "real"), 1u);
  fs::create_symlink("real/later.txt", dir / "dangling");
  ASSERT_TRUE(write_file_atomically(dir / "dangling", bytes("made")));
  EXPECT_EQ(text_of(dir / "real" / "later.txt"), "made");
  EXPECT_TRUE(fs::is_symlink(dir / "dangling"));
  fs::create_symlink("loop", dir / "loop");
  EXPECT_EQ(refusal(dir / "loop"),
            (dir / "loop").string() + ": cannot look at the destination: too many levels of symbolic links");
}

// A failed write says so naming the file, whatever stops it: a folder that is a file (as root, the one
// read-only folder that stays read-only) or a file size limit (a full disk, with the same error path).
TEST(AtomicFile, AFailedWriteNamesTheFileAndLeavesNothing) {
  const fs::path dir = testing::fresh_test_folder("base/atomic_file");
  std::ofstream(dir / "plain") << "x";
  EXPECT_EQ(refusal(dir / "plain" / "out.png"),
            (dir / "plain" / "out.png").string() + ": cannot create file: Not a directory");
  EXPECT_EQ(entries(dir), 1u);

  // ctest runs each test in a process of its own, so the limit ends with it; it is restored all the same.
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  std::signal(SIGXFSZ, SIG_IGN);  // so that write() fails with EFBIG instead of the signal ending the process
  rlimit small = saved;
  small.rlim_cur = 1000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  Status s = write_file_atomically(dir / "big.bin", std::vector<std::byte>(100000, std::byte{7}));
  ::setrlimit(RLIMIT_FSIZE, &saved);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, (dir / "big.bin").string() + ": cannot write file: File too large");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFileSet, AppearsWholeOnCommit) {
  const fs::path dir = testing::fresh_test_folder("base/atomic_file");
  {
    AtomicFileSet set;
    for (const char* name : {"a.txt", "b.txt"}) {
      auto at = set.stage(dir / name);
      ASSERT_TRUE(at) << at.error().message;
      ASSERT_TRUE(write_file_atomically(*at, bytes(name)));
    }
    EXPECT_FALSE(fs::exists(dir / "a.txt"));
    ASSERT_TRUE(set.commit());
  }
  EXPECT_EQ(text_of(dir / "a.txt"), "a.txt");
  EXPECT_EQ(text_of(dir / "b.txt"), "b.txt");
  EXPECT_EQ(entries(dir), 2u);
}

TEST(AtomicFileSet, LeavesNothingWhenOneFileCannotBe) {
  const fs::path dir = testing::fresh_test_folder("base/atomic_file");
  fs::create_directory(dir / "c.json");
  {
    AtomicFileSet set;
    auto a = set.stage(dir / "a.png");
    ASSERT_TRUE(a);
    ASSERT_TRUE(write_file_atomically(*a, bytes("a")));
    auto c = set.stage(dir / "c.json");
    ASSERT_FALSE(c);
    EXPECT_EQ(c.error().message, (dir / "c.json").string() + ": not a regular file, not replaced");
  }
  EXPECT_EQ(entries(dir), 1u);
  EXPECT_TRUE(fs::is_directory(dir / "c.json"));
}

TEST(AtomicFileSet, ANodeMadeWhileWritingIsNotReplacedAndTheSetIsUndone) {
  const fs::path dir = testing::fresh_test_folder("base/atomic_file");
  {
    AtomicFileSet set;
    for (const char* name : {"a.txt", "b.txt"}) ASSERT_TRUE(write_file_atomically(*set.stage(dir / name), bytes(name)));
    ASSERT_TRUE(testing::make_fifo(dir / "b.txt"));
    Status s = set.commit();
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().message, (dir / "b.txt").string() + ": not a regular file, not replaced");
  }
  EXPECT_FALSE(fs::exists(dir / "a.txt"));
  EXPECT_TRUE(testing::is_fifo(dir / "b.txt"));
  EXPECT_EQ(entries(dir), 1u);
}

}  // namespace
}  // namespace urushi
