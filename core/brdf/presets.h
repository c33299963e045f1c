// Named BRDFs of metallic paints and urushi finishes, from published fits to the MERL database (Ngan, Durand &
// Matusik, "Experimental Analysis of BRDF Models", EGSR 2005): each MERL paint as the one-lobe Lafortune fit
// ("gold-metallic-paint") and, where published, the Cook–Torrance fit ("gold-metallic-paint-ct"), plus the
// coloured urushi of the paper (§2.3, §4.1) as Lambert under a clear coat.
#pragma once

#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/brdf/brdf.h"

namespace urushi {

std::vector<std::string> preset_names();

// The preset called `name`; the error lists the names there are.
Result<BrdfPtr> make_preset(const std::string& name);

}  // namespace urushi
