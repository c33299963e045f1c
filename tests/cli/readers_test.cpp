// The stream readers that no command reaches with a FIFO, because a format check refuses it first: a JPEG's
// EXIF exposure (read for `hdr --jpegs` only after the file's type is known) and an OBJ mesh opened directly.
// Each must answer at once, never wait for a writer.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/geometry/obj.h"
#include "core/image/jpeg.h"
#include "tests/support/special_files.h"
#include "tests/support/test_folder.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  return testing::fresh_test_folder("readers");
}

TEST(Readers, AFifoHasNoExifExposureAndIsNoMesh) {
  const fs::path d = scratch();
  ASSERT_TRUE(testing::make_fifo(d / "shot.jpg"));
  EXPECT_FALSE(read_jpeg_exposure_time(d / "shot.jpg").has_value());
  ASSERT_TRUE(testing::make_fifo(d / "cup.obj"));
  const auto mesh = load_obj(d / "cup.obj");
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.error().message, (d / "cup.obj").string() + ": not a regular file");
  EXPECT_TRUE(testing::is_fifo(d / "shot.jpg") && testing::is_fifo(d / "cup.obj"));
}

}  // namespace
}  // namespace urushi
