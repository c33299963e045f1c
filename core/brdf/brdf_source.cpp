#include "core/brdf/brdf_source.h"

#include "core/brdf/presets.h"

namespace urushi {

Result<BrdfPtr> load_brdf(const std::string& spec) { return make_preset(spec); }

}  // namespace urushi
