// `urushi`: the command-line tool. Each subcommand reads files and writes files; errors are one line on stderr
// and a non-zero exit, and no output file is left half-written.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "core/base/thread_pool.h"
#include "core/image/png.h"
#include "kiosk/common/args.h"
#include "kiosk/common/budgets.h"
#include "kiosk/common/exceptions.h"
#include "kiosk/urushi/brdf_command.h"
#include "kiosk/urushi/capture_command.h"
#include "kiosk/urushi/fidelity_command.h"
#include "kiosk/urushi/hdr_command.h"
#include "kiosk/urushi/makie_command.h"
#include "kiosk/urushi/nashiji_command.h"
#include "kiosk/urushi/render_options.h"
#include "kiosk/urushi/spheremap_command.h"
#include "kiosk/urushi/trace_command.h"

namespace urushi::cli {
namespace {

constexpr const char* kUsage =
    "usage: urushi <command> [options]\n"
    "\n"
    "commands:\n"
    "  brdf     tabulate a BRDF in the specular frame (paper section 3.1) and report table accuracy\n"
    "  capture  list cameras and take exposure brackets of an item and its colour samples (section 4.1)\n"
    "  demo     render the built-in demo scene (a makie bowl) to a PNG\n"
    "  fidelity render an exhibit by the kiosk and by the ray tracer and measure the difference (CIEDE2000)\n"
    "  hdr      recover a camera's response and merge exposure brackets to radiance (section 4.1)\n"
    "  makie    decompose a makie photo into the RGBA texture: metal alpha and residual colour (section 4.2)\n"
    "  nashiji  ray trace the built-in nashiji lid, its flakes explicit, mono or in stereo (sections 2.2, 5)\n"
    "  render   render a mesh with a residual texture and a sphere map to a PNG\n"
    "  spheremap  the sphere map of a BRDF under lights, per pixel or by the fast mesh (sections 3.2-3.3)\n"
    "  trace    ray trace makie per pixel: the ground truth of the kiosk's sphere maps (sections 4.1, 6)\n"
    "\n"
    "`urushi <command> --help` describes a command's options.\n";

constexpr const char* kRenderUsage =
    "usage: urushi render [options] --out FILE.png\n"
    "\n"
    "Draws a mesh as the makie pass of the paper (section 4.3): texture unit 0 holds the residual RGBA texture\n"
    "(REPLACE, or MODULATE by the Gouraud colour with --light), unit 1 the metal's sphere map through sphere-map\n"
    "texgen, interpolated by unit 0's alpha (the metal coverage).\n"
    "\n"
    "  --mesh FILE|NAME      OBJ file or built-in shape: bowl, box, tray, sphere, quad (default bowl)\n"
    "  --texture FILE        residual RGBA texture, PNG or JPEG (default: a built-in makie pattern)\n"
    "  --spheremap FILE      sphere map, PNG, JPEG or OpenEXR, or 'none' (default: a built-in gold map)\n"
    "  --size WxH            picture size (default 1280x720)\n"
    "  --eye X,Y,Z           camera position (default: framed from the mesh's bounds)\n"
    "  --target X,Y,Z        point looked at (default: the centre of the mesh's bounds)\n"
    "  --up X,Y,Z            up direction (default 0,1,0)\n"
    "  --fov DEG             vertical field of view (default 40)\n"
    "  --yaw DEG, --pitch DEG  turn the mesh: model-view = lookAt * Rx(pitch) * Ry(yaw)\n"
    "  --filter nearest|bilinear|trilinear   texture filtering (default trilinear)\n"
    "  --anisotropy 1|2|4|8|16  the makie texture's anisotropic filtering (default 1: none)\n"
    "  --samples 1|4         samples per pixel: 4 is 4x multisampling, resolved by a box filter (default 1)\n"
    "  --background R,G,B    clear colour, each in [0, 1] (default 0.08,0.08,0.09)\n"
    "  --cull                cull back faces\n"
    "  --light               Gouraud lighting from one directional light\n"
    "  --threads N           rendering threads, 0 = one per core (default 0)\n"
    "  --memory-budget-mb N  refuse a --size whose buffers need more memory than this (default 4096)\n"
    "  --max-megapixels N    the largest --texture or --spheremap file read, in megapixels (default 67)\n"
    "  --out FILE            the PNG to write\n"
    "  --frames N            render N timed frames and print median_ms=... (after --warmup K untimed ones)\n";

int run_render(const std::string& command, const std::vector<std::string>& argv, bool demo) {
  auto args = Args::parse(command, argv, render_option_names(), render_flag_names());
  if (!args) return fail(args.error());
  auto options = read_render_options(*args);
  if (!options) return fail(options.error());
  if (demo) {
    options->light = true;
    if (options->out.empty()) options->out = "demo.png";
  }
  if (options->out.empty() && options->frames == 0) return fail(Error{command + ": --out FILE is required"});
  auto budget = output_budget_option(*args);
  if (!budget) return fail(budget.error());
  if (Status s = check_output_memory(command, options->width, options->height, kRenderBytesPerPixel * options->samples,
                                     *budget);
      !s)
    return fail(s.error());

  MakiePass scene;
  if (Status s = prepare_makie_pass(*options, scene); !s) return fail(s.error());
  ThreadPool pool(static_cast<unsigned>(options->threads));
  Rasterizer rasterizer(pool);
  Framebuffer framebuffer = make_target(scene);
  Framebuffer resolved;  // a multisampled frame's picture: resolved in the timed frame, as a blit would be
  auto frame = [&] {
    draw_makie_pass(rasterizer, scene, framebuffer);
    if (framebuffer.samples() > 1) rasterizer.resolve(framebuffer, resolved);
  };

  for (int i = 0; i < options->warmup; ++i) frame();
  std::vector<double> times;
  for (int i = 0; i < std::max(1, options->frames); ++i) {
    auto start = std::chrono::steady_clock::now();
    frame();
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  double median =
      times.size() % 2 ? times[times.size() / 2] : 0.5 * (times[times.size() / 2 - 1] + times[times.size() / 2]);
  if (options->frames > 0) std::printf("median_ms=%.3f\n", median);

  if (!options->out.empty()) {
    if (Status s = write_png(options->out, to_picture(framebuffer.samples() > 1 ? resolved : framebuffer)); !s)
      return fail(s.error());
    const auto& stats = rasterizer.last_draw();
    std::fprintf(stderr, "%s: wrote %s (%dx%d, %zu triangles, %zu drawn, %.1f ms, %u threads)\n", command.c_str(),
                 options->out.c_str(), scene.width, scene.height, stats.triangles_in, stats.triangles_set_up, median,
                 pool.size());
  }
  return 0;
}

}  // namespace
}  // namespace urushi::cli

namespace {

int run_command(int argc, char** argv) {
  using namespace urushi::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  std::string command = args[0];
  args.erase(args.begin());
  bool help = asks_for_help(args);
  if (command == "brdf") return run_brdf(args);
  if (command == "spheremap") return run_spheremap(args);
  if (command == "hdr") return run_hdr(args);
  if (command == "capture") return run_capture(args);
  if (command == "makie") return run_makie(args);
  if (command == "trace") return run_trace(args);
  if (command == "nashiji") return run_nashiji(args);
  if (command == "fidelity") return run_fidelity(args);
  if (command == "render" || command == "demo") {
    if (help) {
      std::fputs(kRenderUsage, stdout);
      return 0;
    }
    return run_render("urushi " + command, args, command == "demo");
  }
  std::fprintf(stderr, "urushi: unknown command '%s'\n%s", command.c_str(), kUsage);
  return 2;
}

}  // namespace

// Every library exception and std::bad_alloc end here as one line, never as an abort.
int main(int argc, char** argv) {
  const std::string program = argc > 1 ? std::string("urushi ") + argv[1] : std::string("urushi");
  return urushi::cli::run_catching(program, [&] { return run_command(argc, argv); });
}
