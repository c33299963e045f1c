// The options of `urushi render` and `urushi demo` (and the scene options `urushi trace --mesh` shares): the
// makie pass's own (core/render/makie_pass.h) and what the command does with it — threads, timed frames, the
// output file.
#pragma once

#include <set>
#include <string>

#include "core/base/result.h"
#include "core/render/makie_pass.h"
#include "kiosk/common/args.h"

namespace urushi::cli {

struct RenderOptions : MakiePassOptions {
  int threads = 0;
  std::string out;
  int frames = 0, warmup = 0;
};

// The options shared by every command that renders (see `urushi render --help`).
const std::set<std::string>& render_option_names();
const std::set<std::string>& render_flag_names();
Result<RenderOptions> read_render_options(const Args& args);

}  // namespace urushi::cli
