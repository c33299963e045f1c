// What the fuzz targets found, pinned by message: the inputs are in fixtures/fuzz/<reader>/regressions/, and the
// replay (fuzz.<reader>.replay) checks their time and address space; these cases check what the reader says.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/hdr/bracket.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "core/json/json_reader.h"

namespace urushi {
namespace {

const std::filesystem::path kFuzz = std::filesystem::path(URUSHI_FIXTURES) / "fuzz";

TEST(FuzzFindings, PngTextChunkClaimingHundredsOfMegabytesIsSkippedNotAllocated) {
  // zTXt claims 637 MB in an 87-byte file; skipped unread, the file fails where its image data should be.
  const auto path = kFuzz / "png/regressions/slow-unit-ztxt-637mb";
  auto image = read_png(path);
  ASSERT_FALSE(image.ok());
  EXPECT_EQ(image.error().message.find('\n'), std::string::npos);
  EXPECT_EQ(image.error().message.rfind(path.string() + ": ", 0), 0u) << image.error().message;
}

TEST(FuzzFindings, ExrAttributeLargerThanTheFileIsRefusedBeforeOpenExrAllocatesIt) {
  const auto path = kFuzz / "exr/regressions/slow-unit-attribute-1600mb";
  auto image = read_exr(path);
  ASSERT_FALSE(image.ok());
  EXPECT_EQ(image.error().message,
            path.string() + ": corrupt OpenEXR file (header attribute \"ssion\" claims 1677918208 bytes, 232 remain)");
}

TEST(FuzzFindings, JsonWithANulByteIsASyntaxErrorNotTheTextBeforeIt) {
  // nlohmann stopped at the NUL and accepted [1]; the scan for duplicate keys then ran past the end of what it
  // had accepted (fuzz_exhibit, fuzz_bracket, fuzz_nashiji_coat: a heap overflow and two UBSan reports).
  const std::string text("[1]\0\0{\"a\": ]", 13);
  auto doc = parse_json(text, "x.json");
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.error().message, "x.json:1:4: syntax error: a NUL byte, which JSON text cannot hold");
}

TEST(FuzzFindings, BracketShotNameWithAControlCharacterIsRefusedByName) {
  // "sh\x7ft_1.png": the reader's "no such file" quoted the path raw.
  const auto path = kFuzz / "bracket/regressions/crash-c8987b8ede44b627ecfa2df342a8f0a84e0fd0aa";
  auto bracket = read_bracket(path);
  ASSERT_FALSE(bracket.ok());
  EXPECT_EQ(bracket.error().message, path.string() + ": shot 1: the file name has a control character in it");
}

}  // namespace
}  // namespace urushi
