// The command line of `urushi-kiosk`: its usage text and its options, read with the programs' shared reader
// (kiosk/common/args.h). An exhibit file may come anywhere among the options.
#pragma once

#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/exhibit/exhibit.h"

namespace urushi::kiosk {

extern const char* const kUsage;

struct KioskOptions {
  std::filesystem::path exhibit;
  bool windowed = false, headless = false, overlay = false, benchmark = false, nashiji = false, stereo = false;
  int soak = 0;
  std::filesystem::path out = "out/kiosk";
  int frames = 0;
  double fps = 30;
  std::optional<glm::ivec2> size;
  std::filesystem::path record, replay;
  int threads = 0;
  std::optional<QualityLevel> quality;  // --quality: the level instead of the exhibit's
  bool fixed_quality = false;           // --fixed-quality: no governor
};

Result<KioskOptions> read_options(const std::vector<std::string>& argv);

}  // namespace urushi::kiosk
