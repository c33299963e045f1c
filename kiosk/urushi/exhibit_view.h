// What `urushi trace` and `urushi fidelity` share: an exhibit loaded as the kiosk loads it, optionally with its
// lights replaced by lights given on the command line, a pose read from the command line, and radiance tone-
// mapped as the kiosk's screen shows it.
#pragma once

#include <memory>
#include <set>
#include <string>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/image/image.h"
#include "core/interaction/settings.h"
#include "core/raytrace/makie_tracer.h"
#include "core/render/exhibit_scene.h"
#include "core/render/tone_map.h"
#include "kiosk/common/args.h"

namespace urushi::cli {

// The options these read: exhibit, lights, room-lights, yaw, pitch, distance, light-yaw, light-pitch,
// environment, environment-rotation, environment-intensity.
const std::set<std::string>& exhibit_view_option_names();

// `--exhibit FILE|builtin` (default builtin), `--quality low|medium|high` in place of the exhibit's level (for the
// commands that draw the kiosk's picture and accept it), and `--lights TEXT` (spheremap_command.h's syntax, in the
// camera's frame, point positions in metres) and/or `--room-lights TEXT` (the same, fixed to the room) in place
// of the exhibit's own lights; `--environment FILE|gallery|studio|none` in place of the exhibit's room light,
// turned by --environment-rotation DEG and scaled by --environment-intensity X.
Result<std::unique_ptr<ExhibitScene>> load_exhibit_scene(const Args& args, ThreadPool& pool);

// The exhibit's home pose, changed by --yaw (the piece's turn, degrees), --pitch (the camera's, degrees),
// --distance (metres) and --light-yaw/--light-pitch (the light gesture, degrees), each within the exhibit's
// limits.
Result<Pose> read_pose(const Args& args, const ExhibitScene& scene);

// The switches that give the tracer the kiosk's approximations one by one: --no-shadows,
// --no-coat-transmission, --distant-lights, --sphere-map-shading, and --kiosk-model for all four; --mirrors,
// --all-mirrors.
const std::set<std::string>& trace_flag_names();
extern const char* const kTraceFlagsUsage;
// --spp (default 16) and the switches.
Result<TraceOptions> read_trace_options(const Args& args);
// ", no shadows, distant lights" … for titles; empty for the full truth.
std::string approximations_named(const TraceOptions& options);

// Top-down radiance to the 8-bit picture through the exhibit's exposure and curve (alpha dropped).
ImageRgba8 tone_map(const ImageRgbaF& radiance, const ToneMapper& tone);

}  // namespace urushi::cli
