// --benchmark: the kiosk's sustained frame time on a makie exhibit, without a presenter, with the lights still
// (the turntable turns the piece, the sphere maps keep) and with the light gesture moving them every frame (maps
// remade every frame).
#pragma once

#include "core/base/thread_pool.h"
#include "core/render/exhibit_scene.h"
#include "kiosk/common/kiosk_settings.h"
#include "kiosk/kiosk/options.h"

namespace urushi::kiosk {

// Prints the medians of each run; the exit code.
int benchmark(const KioskOptions& o, const KioskSettings& k, ExhibitScene& scene, ThreadPool& pool);

}  // namespace urushi::kiosk
