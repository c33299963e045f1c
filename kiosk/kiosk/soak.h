// --soak: the kiosk's loop on a makie exhibit without a presenter, on a fast clock, for a long run's memory and
// errors: the recorded visitor (or no input) replayed again and again, so that the state machine cycles
// attract → interactive → spin → return.
#pragma once

#include <vector>

#include "core/base/thread_pool.h"
#include "core/interaction/input.h"
#include "core/render/exhibit_scene.h"
#include "kiosk/common/kiosk_settings.h"
#include "kiosk/kiosk/options.h"

namespace urushi::kiosk {

// Prints the frames, the returns to attract, the errors and the resident memory; non-zero after an error.
int soak(const KioskOptions& o, const KioskSettings& k, ExhibitScene& scene, ThreadPool& pool,
         std::vector<InputEvent> visitor);

}  // namespace urushi::kiosk
