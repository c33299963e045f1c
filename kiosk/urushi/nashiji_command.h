// `urushi nashiji`: the built-in nashiji lid, or the panel of a coat file (--coat, docs/nashiji_file.md), ray
// traced with its explicit flakes (core/nashiji), mono or as a stereo pair — side by side for parallel or
// cross-eyed viewing, and a red–cyan anaglyph (paper Fig. 7) — to PNG (tone-mapped) or OpenEXR (linear
// radiance), with supersampling and a progress bar.
#pragma once

#include <string>
#include <vector>

namespace urushi::cli {

// `argv` is what follows "urushi nashiji". Returns the process exit code.
int run_nashiji(const std::vector<std::string>& argv);

}  // namespace urushi::cli
