// Where a BRDF comes from, as a user names it on the command line or in an exhibit file: a preset name
// (presets.h), a specular-frame table file (table_file.h) or a MERL binary file (merl.h).
#pragma once

#include <string>

#include "core/base/result.h"
#include "core/brdf/brdf.h"

namespace urushi {

// `spec` is a preset name, or a path: MERL files are recognised by their header, tables by their first line.
// Errors name the file (or list the presets) in one line.
Result<BrdfPtr> load_brdf(const std::string& spec);

}  // namespace urushi
