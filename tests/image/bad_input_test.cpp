// Inputs and destinations every reader and writer must survive with a one-line Error naming the file, and
// the promise that a failed write leaves nothing behind: neither the file nor a temporary beside it.
#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "core/image/exr.h"
#include "core/image/image_io.h"
#include "core/image/jpeg.h"
#include "core/image/png.h"
#include "tests/image/patterns.h"
#include "tests/image/test_support.h"

namespace urushi {
namespace {

using testing::fails_naming;
using testing::folder_entries;
using testing::test_folder;

struct Reader {
  const char* name;
  std::function<::testing::AssertionResult(const std::filesystem::path&)> fails;
};

template <class Read>
Reader reader(const char* name, Read read) {
  return {name, [read](const std::filesystem::path& path) { return fails_naming(read(path), path); }};
}

// Lambdas, not the functions themselves: the readers' pixel budget is a defaulted argument.
std::vector<Reader> all_readers() {
  using Path = const std::filesystem::path&;
  return {reader("read_png", [](Path p) { return read_png(p); }),
          reader("read_png16", [](Path p) { return read_png16(p); }),
          reader("read_jpeg", [](Path p) { return read_jpeg(p); }),
          reader("read_exr", [](Path p) { return read_exr(p); }),
          reader("read_image_rgba8", [](Path p) { return read_image_rgba8(p); }),
          reader("read_image_float", [](Path p) { return read_image_float(p); }),
          reader("detect_image_format", detect_image_format)};
}

struct Writer {
  const char* name;
  const char* extension;
  std::function<Status(const std::filesystem::path&)> write;
};

std::vector<Writer> all_writers() {
  return {
      {"write_png", ".png", [](const auto& p) { return write_png(p, fixtures::checker_pattern()); }},
      {"write_png16", ".png",
       [](const auto& p) {
         return write_png16(p, ImageRgba16(3, 2, Rgba16{1, 2, 3, 4}));
       }},
      {"write_exr half", ".exr", [](const auto& p) { return write_exr(p, fixtures::radiance_pattern()); }},
      {"write_exr float", ".exr",
       [](const auto& p) { return write_exr(p, fixtures::radiance_pattern(), ExrPixelType::Float); }},
      {"write_image", ".png", [](const auto& p) { return write_image(p, fixtures::checker_pattern()); }},
  };
}

TEST(BadInput, NonexistentPath) {
  auto folder = test_folder();
  for (const char* name : {"missing.png", "missing.jpg", "missing.exr"}) {
    for (const Reader& r : all_readers()) {
      auto result = r.fails(folder / name);
      EXPECT_TRUE(result) << r.name << ": " << result.message();
    }
  }
  auto image = read_png(folder / "missing.png");
  EXPECT_EQ(image.error().message, (folder / "missing.png").string() + ": no such file");
}

TEST(BadInput, DirectoryPath) {
  auto folder = test_folder();
  std::filesystem::create_directory(folder / "dir.png");
  for (const Reader& r : all_readers()) {
    auto result = r.fails(folder / "dir.png");
    EXPECT_TRUE(result) << r.name << ": " << result.message();
  }
  EXPECT_NE(read_exr(folder / "dir.png").error().message.find("directory"), std::string::npos);
}

TEST(BadInput, ZeroByteFile) {
  auto folder = test_folder();
  for (const char* name : {"empty.png", "empty.jpg", "empty.exr"}) {
    testing::write_bytes(folder / name, {});
    for (const Reader& r : all_readers()) {
      auto result = r.fails(folder / name);
      EXPECT_TRUE(result) << r.name << " on " << name << ": " << result.message();
    }
  }
  EXPECT_EQ(read_jpeg(folder / "empty.jpg").error().message,
            (folder / "empty.jpg").string() + ": empty file (0 bytes)");
}

TEST(BadInput, WrongFormatForTheReader) {
  auto png = testing::fixture("checker.png"), jpeg = testing::fixture("gradient.jpg");
  auto exr = testing::fixture("radiance.exr");
  EXPECT_TRUE(fails_naming(read_png(jpeg), jpeg));
  EXPECT_TRUE(fails_naming(read_jpeg(exr), exr));
  EXPECT_TRUE(fails_naming(read_exr(png), png));
  EXPECT_TRUE(fails_naming(read_png16(exr), exr));
}

TEST(BadInput, EveryCommittedBadFixtureFailsEveryReader) {
  for (const char* name : {"truncated.png", "corrupt.exr"}) {
    for (const Reader& r : all_readers()) {
      if (std::string(r.name) == "detect_image_format") continue;  // the magic bytes are intact
      auto result = r.fails(testing::fixture(name));
      EXPECT_TRUE(result) << r.name << " on " << name << ": " << result.message();
    }
  }
}

TEST(BadInput, WriteIntoNonexistentFolderLeavesNothing) {
  auto folder = test_folder();
  for (const Writer& w : all_writers()) {
    auto path = folder / "no-such-folder" / (std::string("out") + w.extension);
    Status status = w.write(path);
    EXPECT_TRUE(fails_naming(status, path)) << w.name;
  }
  EXPECT_TRUE(folder_entries(folder).empty());
}

TEST(BadInput, FailedRenameLeavesNoTemporary) {
  // The destination is a non-empty directory, so encoding and the temporary file succeed and only the final
  // rename fails: the temporary must be cleaned up.
  auto folder = test_folder();
  std::set<std::string> destinations;
  for (const Writer& w : all_writers()) {
    auto path = folder / (std::string("taken") + w.extension);
    std::filesystem::create_directories(path / "keep");
    destinations.insert(path.filename());
    Status status = w.write(path);
    EXPECT_TRUE(fails_naming(status, path)) << w.name;
    EXPECT_EQ(folder_entries(folder), std::vector<std::string>(destinations.begin(), destinations.end())) << w.name;
    EXPECT_EQ(folder_entries(path), std::vector<std::string>{"keep"}) << w.name;
  }
}

TEST(BadInput, FailedWriteKeepsTheOldFile) {
  auto folder = test_folder();
  ASSERT_TRUE(write_png(folder / "a.png", fixtures::checker_pattern()).ok());
  EXPECT_FALSE(write_png(folder / "a.png", ImageRgba8()).ok());
  EXPECT_EQ(read_png(folder / "a.png").value(), fixtures::checker_pattern());
  ASSERT_TRUE(write_exr(folder / "a.exr", fixtures::radiance_pattern()).ok());
  EXPECT_FALSE(write_exr(folder / "a.exr", ImageRgbaF(0, 0)).ok());
  EXPECT_EQ(read_exr(folder / "a.exr").value(), fixtures::radiance_pattern());
  EXPECT_EQ(folder_entries(folder), (std::vector<std::string>{"a.exr", "a.png"}));
}

TEST(BadInput, GarbageNeverCrashes) {
  // Deterministic pseudo-random files behind each valid signature: every reader must return, ok or not.
  auto folder = test_folder();
  const std::vector<std::vector<std::byte>> signatures = {
      {std::byte{0x89}, std::byte{'P'}, std::byte{'N'}, std::byte{'G'}, std::byte{'\r'}, std::byte{'\n'},
       std::byte{0x1a}, std::byte{'\n'}},
      {std::byte{0xFF}, std::byte{0xD8}, std::byte{0xFF}},
      {std::byte{0x76}, std::byte{0x2f}, std::byte{0x31}, std::byte{0x01}},
  };
  std::uint32_t state = 12345;
  for (int round = 0; round < 20; ++round) {
    for (std::size_t s = 0; s < signatures.size(); ++s) {
      auto bytes = signatures[s];
      for (int i = 0; i < 64 + round * 40; ++i) {
        state = state * 1664525u + 1013904223u;
        bytes.push_back(static_cast<std::byte>(state >> 24));
      }
      auto path = folder / ("garbage" + std::to_string(round) + "-" + std::to_string(s));
      testing::write_bytes(path, bytes);
      for (const Reader& r : all_readers()) {
        if (std::string(r.name) == "detect_image_format") continue;
        auto result = r.fails(path);
        EXPECT_TRUE(result) << r.name << " on " << path << ": " << result.message();
      }
    }
  }
}

}  // namespace
}  // namespace urushi
