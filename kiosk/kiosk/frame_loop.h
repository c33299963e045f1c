// The kiosk's one frame loop, for every stage (stage.h). Each frame it polls the presenter (a window, or
// headless PNG frames) for input, adds the replayed visitor's, feeds both with the clock to the Interaction
// state machine (core/interaction), and has the stage draw the pose it answers with. Once a second at most it
// looks at the exhibit file's modification time and, when it changed, makes the stage again: a broken file
// keeps the error card up, a fixed one is shown with a fresh interaction. A bad frame or a failed present is
// logged (at most once per KioskSettings::log_interval_s) and the kiosk carries on; only the operator's chord,
// the window's end or --frames stop it. The clock is the wall clock in a window and frame / --fps headless, so
// that headless frames are the same on any machine.
#pragma once

#include "core/base/thread_pool.h"
#include "kiosk/common/kiosk_settings.h"
#include "kiosk/kiosk/options.h"
#include "kiosk/kiosk/stage.h"

namespace urushi::kiosk {

// Runs the loop until it stops; the program's exit code (a broken file under --headless, an unusable presenter
// or input file: one line on stderr and 1).
int run_frame_loop(KioskOptions options, const KioskSettings& settings, const StageSource& source);

}  // namespace urushi::kiosk
