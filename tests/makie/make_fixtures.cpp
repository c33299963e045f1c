// Writes fixtures/decompose (see its README): a small sRGB photo of a synthetic makie item with known
// colours, photos of its sample boards, and a truncated copy of the photo. Run: make_decompose_fixtures
// OUTPUT_DIR.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/read_file.h"
#include "core/image/colour.h"
#include "core/image/png.h"
#include "tests/makie/fixture_colours.h"
#include "tests/makie/synthetic_item.h"

int main(int argc, char** argv) {
  using namespace urushi;
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_decompose_fixtures OUTPUT_DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const auto item =
      testing::make_item(testing::kFixtureWidth, testing::kFixtureHeight,
                         {testing::kFixtureRed, testing::kFixtureGreen, testing::kFixtureWhite}, testing::kFixtureGold);
  auto check = [](const Status& s) {
    if (!s) {
      std::fprintf(stderr, "%s\n", s.error().message.c_str());
      std::exit(1);
    }
  };
  check(write_png(dir / "item.png", to_srgb8(item.radiance)));
  const std::pair<const char*, glm::vec3> samples[] = {{"red_sample.png", testing::kFixtureRed},
                                                       {"green_sample.png", testing::kFixtureGreen},
                                                       {"white_sample.png", testing::kFixtureWhite},
                                                       {"gold_sample.png", testing::kFixtureGold}};
  unsigned seed = 1;
  for (const auto& [name, colour] : samples)
    check(write_png(dir / name, to_srgb8(testing::noisy_sample(colour, 16, 0.02f, seed++))));
  auto bytes = read_file(dir / "item.png");
  if (!bytes) return 1;
  bytes->resize(bytes->size() / 2);
  check(write_file_atomically(dir / "truncated.png", *bytes));
  return 0;
}
