#include "kiosk/urushi/hdr_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/base/atomic_file.h"
#include "core/base/thread_pool.h"
#include "core/hdr/calibrate.h"
#include "core/hdr/linearise.h"
#include "core/hdr/merge.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "kiosk/common/args.h"
#include "kiosk/common/budgets.h"
#include "kiosk/urushi/progress.h"

namespace urushi::cli {
namespace {

constexpr const char* kUsage =
    "usage: urushi hdr calibrate|merge|linearise [options]\n"
    "\n"
    "Radiance from photographs (paper section 4.1), after Debevec & Malik 1997.\n"
    "\n"
    "urushi hdr calibrate (--bracket SIDECAR.json | --jpegs A.jpg,B.jpg,...) --out camera.response\n"
    "  Recovers the camera's response g(z) = ln(E dt) per colour channel from a bracket of exposures.\n"
    "  --samples N           calibration pixels, stratified by brightness from smooth areas (default 1000)\n"
    "  --lambda L            smoothness of g (default 10)\n"
    "  --neutral x,y,w,h     a grey card in the frame: red and blue are shifted so that it comes out R=G=B\n"
    "                        (without it each channel has g(mid) = 0); stored in the response file\n"
    "\n"
    "urushi hdr merge (--bracket SIDECAR.json | --jpegs ...) --response camera.response --out radiance.exr\n"
    "  Merges the bracket per channel into linear float RGBA. Channels black or clipped in every shot are\n"
    "  flagged: alpha 0, value the bound the bracket gives (clipped: from the shortest shot, a lower bound;\n"
    "  black: from the longest, an upper bound).\n"
    "  --mask FILE.png       R, G, B = 255 where that channel is flagged\n"
    "\n"
    "urushi hdr linearise --in PHOTO.png|.jpg --out linear.exr\n"
    "  One photograph through a transfer curve, for pictures with nothing too bright or too dark.\n"
    "  --gamma srgb|G        the camera's curve: exact sRGB (default) or code^G\n"
    "\n"
    "  --threads N           threads, 0 = one per core (default 0)\n"
    "  --max-megapixels N    the largest photo read, in megapixels (default 67, 2^26 pixels); a bracket's\n"
    "                        shots together may have 8 times as many, and it has at most 64 shots\n"
    "\n"
    "A sidecar is JSON: {\"format\": \"urushi-bracket 1\", \"shots\": [{\"file\": \"a.png\", \"exposure_s\": 0.002}, "
    "...]}\n"
    "with file names relative to it and exposures strictly increasing. 8-bit shots have 256 codes, 16-bit PNG\n"
    "shots are binned to 1024. With --jpegs the exposures come from EXIF and the files may be in any order.\n";

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Result<FrameRect> parse_rect(const Args& args, const std::string& name, const std::string& text) {
  FrameRect r;
  char c1 = 0, c2 = 0, c3 = 0;
  std::istringstream in(text);
  if (!(in >> r.x >> c1 >> r.y >> c2 >> r.width >> c3 >> r.height) || c1 != ',' || c2 != ',' || c3 != ',' || !in.eof())
    return args.error(name, "expects x,y,w,h in pixels, got '" + text + "'");
  return r;
}

Result<Bracket> load_bracket(const Args& args, const std::string& command) {
  auto max_pixels = pixel_budget_option(args);
  if (!max_pixels) return max_pixels.error();
  const auto sidecar = args.text("bracket");
  const auto jpegs = args.text("jpegs");
  if (sidecar && jpegs) return args.error("bracket", "and --jpegs are alternatives: give one");
  if (sidecar) return read_bracket(*sidecar, *max_pixels);
  if (!jpegs) return Error{command + ": --bracket SIDECAR.json or --jpegs A.jpg,B.jpg,... is required"};
  std::vector<std::filesystem::path> files;
  std::stringstream list(*jpegs);
  std::string one;
  while (std::getline(list, one, ','))
    if (!one.empty()) files.emplace_back(one);
  return read_jpeg_bracket(files, *max_pixels);
}

int calibrate(const std::vector<std::string>& argv) {
  const std::string command = "urushi hdr calibrate";
  auto args = Args::parse(command, argv,
                          {"bracket", "jpegs", "samples", "lambda", "neutral", "out", "threads", "max-megapixels"}, {});
  if (!args) return fail(args.error());
  const std::string out = args->text("out").value_or("");
  if (out.empty()) return fail(Error{command + ": --out camera.response is required"});
  auto samples = args->integer("samples", CalibrationOptions{}.samples, 10, 1000000);
  auto lambda = args->number("lambda", static_cast<float>(CalibrationOptions{}.lambda), 0.0f, 1e6f);
  auto threads = args->integer("threads", 0, 0, 256);
  if (!samples) return fail(samples.error());
  if (!lambda) return fail(lambda.error());
  if (!threads) return fail(threads.error());
  CalibrationOptions options;
  options.samples = *samples;
  options.lambda = *lambda;
  if (auto text = args->text("neutral")) {
    auto rect = parse_rect(*args, "neutral", *text);
    if (!rect) return fail(rect.error());
    options.neutral = *rect;
  }
  const auto start = std::chrono::steady_clock::now();
  auto bracket = load_bracket(*args, command);
  if (!bracket) return fail(bracket.error());
  if (options.neutral)
    if (Status s = check_rect(command + ": --neutral", *options.neutral, bracket->width, bracket->height); !s)
      return fail(s.error());
  ThreadPool pool(static_cast<unsigned>(*threads));
  Result<Calibration> cal = Error{};
  {
    Progress progress("calibrating", 1);
    cal = calibrate_response(*bracket, options, pool);
    progress.advance();
  }
  if (!cal) return fail(cal.error());
  if (Status s = write_response(out, cal->response); !s) return fail(s.error());
  std::fprintf(stderr, "%s: wrote %s (%zu shots, %dx%d, %d levels, %zu samples, %s, %.3f s)\n", command.c_str(),
               out.c_str(), bracket->shots(), bracket->width, bracket->height, bracket->levels, cal->samples,
               cal->response.balance.c_str(), seconds_since(start));
  return 0;
}

int merge(const std::vector<std::string>& argv) {
  const std::string command = "urushi hdr merge";
  auto args =
      Args::parse(command, argv, {"bracket", "jpegs", "response", "out", "mask", "threads", "max-megapixels"}, {});
  if (!args) return fail(args.error());
  const std::string out = args->text("out").value_or("");
  const std::string mask = args->text("mask").value_or("");
  const std::string response_file = args->text("response").value_or("");
  if (out.empty()) return fail(Error{command + ": --out radiance.exr is required"});
  if (response_file.empty()) return fail(Error{command + ": --response camera.response is required"});
  auto threads = args->integer("threads", 0, 0, 256);
  if (!threads) return fail(threads.error());
  const auto start = std::chrono::steady_clock::now();
  auto response = read_response(response_file);
  if (!response) return fail(response.error());
  auto bracket = load_bracket(*args, command);
  if (!bracket) return fail(bracket.error());
  ThreadPool pool(static_cast<unsigned>(*threads));
  Result<MergedRadiance> merged = Error{};
  {
    Progress progress("merging", 1);
    merged = merge_bracket(*bracket, *response, pool);
    progress.advance();
  }
  if (!merged) return fail(error_at(response_file, merged.error().message));
  // Float, not half: a lacquer scene's gold highlights over its black can exceed half's range and precision.
  AtomicFileSet files;  // the radiance and its mask: all or nothing
  if (Status s = files.write(
          out, [&](const std::filesystem::path& at) { return write_exr(at, merged->radiance, ExrPixelType::Float); });
      !s)
    return fail(s.error());
  if (!mask.empty())
    if (Status s = files.write(mask, [&](const std::filesystem::path& at) { return write_png(at, merged->mask); }); !s)
      return fail(s.error());
  if (Status s = files.commit(); !s) return fail(s.error());
  std::fprintf(stderr,
               "%s: wrote %s (%zu shots, %dx%d, %zu flagged pixels: %zu clipped and %zu black channels, %.3f s)\n",
               command.c_str(), out.c_str(), bracket->shots(), bracket->width, bracket->height, merged->flagged_pixels,
               merged->bright_flags, merged->dark_flags, seconds_since(start));
  return 0;
}

int linearise_command(const std::vector<std::string>& argv) {
  const std::string command = "urushi hdr linearise";
  auto args = Args::parse(command, argv, {"in", "out", "gamma", "max-megapixels"}, {});
  if (!args) return fail(args.error());
  const std::string in = args->text("in").value_or("");
  const std::string out = args->text("out").value_or("");
  if (in.empty()) return fail(Error{command + ": --in PHOTO is required"});
  if (out.empty()) return fail(Error{command + ": --out linear.exr is required"});
  auto transfer = parse_transfer_curve(command + ": --gamma", args->text("gamma").value_or("srgb"));
  if (!transfer) return fail(transfer.error());
  auto max_pixels = pixel_budget_option(*args);
  if (!max_pixels) return fail(max_pixels.error());
  const auto start = std::chrono::steady_clock::now();
  auto image = read_linearised(in, *transfer, *max_pixels);
  if (!image) return fail(image.error());
  if (Status s = write_exr(out, *image, ExrPixelType::Float); !s) return fail(s.error());
  char curve[32] = "sRGB";
  if (!transfer->srgb) std::snprintf(curve, sizeof curve, "gamma %g", transfer->gamma);
  std::fprintf(stderr, "%s: wrote %s (%dx%d, %s, %.3f s)\n", command.c_str(), out.c_str(), image->width(),
               image->height(), curve, seconds_since(start));
  return 0;
}

}  // namespace

int run_hdr(const std::vector<std::string>& argv) {
  if (argv.empty()) return fail(Error{"urushi hdr: expected calibrate, merge or linearise (see --help)"});
  if (argv[0] == "--help" || argv[0] == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (asks_for_help(rest)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argv[0] == "calibrate") return calibrate(rest);
  if (argv[0] == "merge") return merge(rest);
  if (argv[0] == "linearise" || argv[0] == "linearize") return linearise_command(rest);
  return fail(Error{"urushi hdr: unknown subcommand '" + argv[0] + "' (calibrate, merge or linearise; see --help)"});
}

}  // namespace urushi::cli
