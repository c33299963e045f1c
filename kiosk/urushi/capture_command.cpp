#include "kiosk/urushi/capture_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "core/base/thread_pool.h"
#include "core/hdr/bracket.h"
#include "core/hdr/calibrate.h"
#include "core/hdr/merge.h"
#include "core/image/exr.h"
#include "core/image/png.h"
#include "core/makie/basis.h"
#include "core/makie/decompose.h"
#include "core/makie/photo.h"
#include "core/makie/texture.h"
#include "kiosk/common/args.h"
#include "platform/capture/bracketing.h"
#include "platform/capture/camera.h"
#include "platform/capture/libcamera_backend.h"

namespace urushi::cli {
namespace {

namespace fs = std::filesystem;
using namespace urushi::capture;

// As in `urushi makie`: without a white reference the metal's strongest channel stands for 90 % of white.
constexpr float kMetalReflectance = 0.9f;

constexpr const char* kUsage =
    "usage: urushi capture --list\n"
    "       urushi capture --camera ID --out DIR [options]\n"
    "\n"
    "Exposure brackets of a makie item and of its colour samples (paper section 4.1), with manual exposure and\n"
    "gain, every shot saved as it arrives: DIR/<name>/shot_K.png and DIR/<name>/bracket.json (urushi-bracket 1,\n"
    "the exposures read back from the camera; \"complete\": false until the last shot).\n"
    "\n"
    "  --list                the cameras of every backend built in, with their formats\n"
    "  --camera ID           v4l2:/dev/videoN, libcamera:<id> or fixture:<folder with bracket.json>\n"
    "                        (fixture options: fixture:DIR?stale=N&metadata=0|1&vanish=N); {name} in the\n"
    "                        id is replaced by each subject's name, the camera reopened per subject\n"
    "  --out DIR             where the brackets go (one folder per subject)\n"
    "  --item NAME           the item's folder name (default item)\n"
    "  --samples A,B,...     colour samples taken after the item, in order (e.g. black,red,gold)\n"
    "  --pause               wait for Enter before each subject (to move the camera or the sample)\n"
    "  --shots N             shots per bracket (default 9), one stop apart (--stops S)\n"
    "  --middle SECONDS      the middle shot's exposure (default 1/32 s = 0.03125); out-of-range exposures\n"
    "                        are clamped and reported, duplicates after clamping skipped\n"
    "  --gain G              analogue gain (default 1)\n"
    "  --format FOURCC --size WxH   the camera's pixel format and size (default: its largest)\n"
    "  --merge               then merge every bracket to DIR/<name>.exr (urushi hdr merge), with the response\n"
    "                        --response FILE or one calibrated from the item's bracket (DIR/camera.response)\n"
    "  --makie               then the makie texture DIR/texture.png (urushi makie): samples as urushi colours,\n"
    "                        --metal NAME as the metal (default: gold if sampled, else the last sample)\n"
    "  --threads N           threads for merge and makie, 0 = one per core (default 0)\n"
    "\n"
    "Progress goes to stdout shot by shot; an error is one line on stderr, the shots taken stay on disk and\n"
    "nothing is merged from an incomplete bracket.\n";

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string format_text(const FrameFormat& f) {
  return f.fourcc + " " + std::to_string(f.width) + "x" + std::to_string(f.height);
}

int list() {
  const std::vector<CameraInfo> cameras = list_cameras();
  if (!libcamera_built())
    std::printf("libcamera: not built in\n");
  else if (auto lc = list_libcamera_cameras_checked(); !lc)
    std::printf("%s\n", lc.error().message.c_str());
  else
    std::printf("libcamera %s: %zu cameras\n", libcamera_version().c_str(), lc->size());
  if (cameras.empty()) std::printf("no camera found (a fixture folder works too: --camera fixture:DIR)\n");
  for (const CameraInfo& c : cameras) {
    std::printf("%s  (%s, %s)\n", c.id.c_str(), c.name.c_str(), c.backend.c_str());
    auto camera = open_camera(c.id);
    if (!camera) {
      std::printf("  %s\n", camera.error().message.c_str());
      continue;
    }
    for (const FrameFormat& f : (*camera)->formats()) std::printf("  %s\n", format_text(f).c_str());
  }
  return 0;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string one;
  while (std::getline(s, one, ',')) out.push_back(one);
  return out;
}

bool good_name(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && std::all_of(n.begin(), n.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
}

// What `urushi capture` was asked for, checked.
struct CaptureOptions {
  std::string camera_id, out, item;
  std::vector<std::string> samples;  // after the item, in order
  BracketOptions bracket;
  int threads = 0;
  std::optional<std::string> fourcc;
  glm::ivec2 size{0, 0};  // 0: any
  bool pause = false, merge = false, makie = false;
  std::string metal;  // with makie: the sample that is the metal
  std::optional<CameraResponse> response;

  // "{name}" in the id: one camera per subject, reopened for each (fixture folders, one bracket per subject).
  bool camera_per_subject() const { return camera_id.find("{name}") != std::string::npos; }
  std::string camera_for(const std::string& name) const {
    const std::size_t at = camera_id.find("{name}");
    if (at == std::string::npos) return camera_id;
    return camera_id.substr(0, at) + name + camera_id.substr(at + 6);
  }
  std::vector<std::string> subjects() const {
    std::vector<std::string> all{item};
    all.insert(all.end(), samples.begin(), samples.end());
    return all;
  }
};

Result<CaptureOptions> read_capture_options(const std::string& command, const Args& args) {
  CaptureOptions o;
  o.camera_id = args.text("camera").value_or("");
  o.out = args.text("out").value_or("");
  if (o.camera_id.empty()) return Error{command + ": --camera ID is required (see --list)"};
  if (o.out.empty()) return Error{command + ": --out DIR is required"};
  o.item = args.text("item").value_or("item");
  if (!good_name(o.item)) return args.error("item", "'" + o.item + "' must be letters, digits, - or _");
  if (auto s = args.text("samples")) o.samples = split(*s);
  for (const std::string& s : o.samples)
    if (!good_name(s) || s == o.item || std::count(o.samples.begin(), o.samples.end(), s) > 1)
      return args.error("samples", "'" + s + "' must be a distinct name of letters, digits, - or _");
  auto shots = args.integer("shots", kDefaultShots, 2, 32);
  auto stops = args.number("stops", static_cast<float>(kDefaultStops), 0.1f, 4.0f);
  auto middle = args.number("middle", 1.0f / 32, 1e-6f, 3600.0f);
  auto gain = args.number("gain", 1.0f, 0.01f, 1000.0f);
  auto threads = args.integer("threads", 0, 0, 256);
  auto size = args.size("size", {0, 0}, 65535);
  for (const Error* e :
       {shots ? nullptr : &shots.error(), stops ? nullptr : &stops.error(), middle ? nullptr : &middle.error(),
        gain ? nullptr : &gain.error(), threads ? nullptr : &threads.error(), size ? nullptr : &size.error()})
    if (e) return *e;
  o.bracket.shots = *shots;
  o.bracket.stops = *stops;
  o.bracket.middle_exposure_s = *middle;
  o.bracket.gain = *gain;
  o.threads = *threads;
  o.size = *size;
  o.fourcc = args.text("format");
  o.pause = args.flag("pause");
  o.makie = args.flag("makie");
  o.merge = args.flag("merge") || o.makie;
  if (args.text("response") && !o.merge) return args.error("response", "needs --merge");
  const std::vector<std::string>& samples = o.samples;
  if (o.makie) {
    if (samples.size() < 2) return args.error("makie", "needs --samples with one to three urushi and a metal");
    o.metal = args.text("metal").value_or(
        std::find(samples.begin(), samples.end(), "gold") != samples.end() ? "gold" : samples.back());
    if (std::find(samples.begin(), samples.end(), o.metal) == samples.end())
      return args.error("metal", "'" + o.metal + "' is not among --samples");
    if (samples.size() > 4) return args.error("samples", "one to three urushi and a metal for --makie");
  } else if (args.text("metal")) {
    return args.error("metal", "needs --makie");
  }
  if (auto r = args.text("response")) {
    auto read = read_response(*r);
    if (!read) return read.error();
    o.response = std::move(*read);
  }
  return o;
}

// The camera `id` set to the format asked for (both parts must be offered together), else the largest offered.
Result<std::unique_ptr<Camera>> open_configured(const std::string& command, const CaptureOptions& o,
                                                const std::string& id) {
  auto camera = open_camera(id);
  if (!camera) return camera.error();
  const std::vector<FrameFormat> offered = (*camera)->formats();
  if (offered.empty()) return error_at(id, "offers no frame format");
  std::optional<FrameFormat> chosen;
  for (const FrameFormat& f : offered) {
    if (o.fourcc && f.fourcc != *o.fourcc) continue;
    if (o.size.x && (f.width != o.size.x || f.height != o.size.y)) continue;
    if (!chosen || f.width * f.height > chosen->width * chosen->height) chosen = f;
  }
  if (!chosen) {
    std::string all;
    for (const FrameFormat& f : offered) all += (all.empty() ? "" : ", ") + format_text(f);
    std::string wanted = o.fourcc.value_or("any");
    if (o.size.x) wanted += ' ' + std::to_string(o.size.x) + 'x' + std::to_string(o.size.y);
    return error_at(id, "format " + wanted + " not offered (offers " + all + ")");
  }
  if (Status s = (*camera)->configure(*chosen); !s) return s.error();
  std::printf("%s: %s, %s\n", command.c_str(), id.c_str(), format_text(*chosen).c_str());
  return std::move(*camera);
}

// Every subject's bracket, saved shot by shot as it arrives, with progress on stdout; the shots taken.
Result<std::size_t> take_brackets(const std::string& command, const CaptureOptions& o) {
  auto camera = open_configured(command, o, o.camera_for(o.item));
  if (!camera) return camera.error();
  const std::vector<std::string> subjects = o.subjects();
  std::size_t total_shots = 0;
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    const std::string& name = subjects[i];
    if (i > 0 && o.camera_per_subject()) {
      camera = open_configured(command, o, o.camera_for(name));
      if (!camera) return camera.error();
    }
    if (o.pause) {
      std::printf("point the camera at %s and press Enter\n", name.c_str());
      std::fflush(stdout);
      std::string line;
      std::getline(std::cin, line);
    }
    const fs::path folder = fs::path(o.out) / name;
    std::printf("%s: bracket of %s into %s\n", command.c_str(), name.c_str(), folder.string().c_str());
    std::fflush(stdout);
    auto bracket = take_bracket(**camera, o.bracket, folder, [&](const Shot& s, int k, int n) {
      std::printf("  %s %d/%d: %s (%s%s), gain %.3g, %d stale frames dropped\n", name.c_str(), k + 1, n,
                  exposure_text(s.exposure_s).c_str(), s.confirmed ? "read back" : "as set",
                  s.clamped ? ", clamped" : "", s.gain, s.dropped);
      std::fflush(stdout);
    });
    if (!bracket) return error_at(command, bracket.error().message);
    for (const std::string& note : bracket->notes) std::printf("  note: %s\n", note.c_str());
    total_shots += bracket->shots.size();
  }
  return total_shots;
}

// Every bracket merged to radiance (subject order), each written as DIR/<name>.exr, with the response given
// or calibrated from the item's bracket. The brackets are read back from disk, so what is merged is exactly
// what was saved.
Result<std::vector<ImageRgbaF>> merge_brackets(const std::string& command, const CaptureOptions& o, ThreadPool& pool) {
  const std::vector<std::string> subjects = o.subjects();
  std::vector<Bracket> brackets;
  for (const std::string& name : subjects) {
    const fs::path sidecar = fs::path(o.out) / name / "bracket.json";
    if (bracket_incomplete(sidecar)) return error_at(sidecar.string(), "incomplete bracket, not merged");
    auto b = read_bracket(sidecar);
    if (!b) return b.error();
    brackets.push_back(std::move(*b));
  }
  CameraResponse response;
  if (o.response) {
    response = *o.response;
  } else {
    auto cal = calibrate_response(brackets[0], CalibrationOptions{}, pool);
    if (!cal) return cal.error();
    response = cal->response;
    const fs::path file = fs::path(o.out) / "camera.response";
    if (Status s = write_response(file, response); !s) return s.error();
    std::printf("%s: calibrated the response from %s (%zu samples): %s\n", command.c_str(), o.item.c_str(),
                cal->samples, file.string().c_str());
  }
  std::vector<ImageRgbaF> radiance;
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    auto merged = merge_bracket(brackets[i], response, pool);
    if (!merged) return error_at(brackets[i].source, merged.error().message);
    const fs::path file = fs::path(o.out) / (subjects[i] + ".exr");
    if (Status s = write_exr(file, merged->radiance, ExrPixelType::Float); !s) return s.error();
    std::printf("%s: merged %s (%zu flagged pixels): %s\n", command.c_str(), subjects[i].c_str(),
                merged->flagged_pixels, file.string().c_str());
    radiance.push_back(std::move(merged->radiance));
  }
  return radiance;
}

// The makie texture DIR/texture.png from the item's radiance, the samples' mean colours as the basis (Eq. 3).
Status write_makie_texture(const std::string& command, const CaptureOptions& o, const std::vector<ImageRgbaF>& radiance,
                           ThreadPool& pool, std::chrono::steady_clock::time_point start) {
  const std::vector<std::string> subjects = o.subjects();
  MakieColours colours;
  for (std::size_t i = 1; i < subjects.size(); ++i) {
    auto c = robust_mean(radiance[i], std::nullopt, (fs::path(o.out) / (subjects[i] + ".exr")).string());
    if (!c) return c.error();
    if (subjects[i] == o.metal)
      colours.metal = *c;
    else
      colours.urushi.push_back(*c);
  }
  auto basis = make_makie_basis(colours, kMaxMakieCondition, command + ": --samples");
  if (!basis) return basis.error();
  const float strongest = std::max({colours.metal.x, colours.metal.y, colours.metal.z});
  const ImageRgbaF decomposition = decompose_makie(radiance[0], *basis, pool);
  const ImageRgba8 texture = makie_texture(decomposition, glm::vec3(kMetalReflectance / strongest), pool);
  const fs::path file = fs::path(o.out) / "texture.png";
  if (Status s = write_png(file, texture); !s) return s;
  std::printf("%s: makie texture %s (metal %s on %.1f%% of texels); done in %.3f s\n", command.c_str(),
              file.string().c_str(), o.metal.c_str(), 100.0 * metal_share(decomposition), since(start));
  return {};
}

}  // namespace

int run_capture(const std::vector<std::string>& argv) {
  const std::string command = "urushi capture";
  if (asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  auto args = Args::parse(command, argv,
                          {"camera", "out", "item", "samples", "shots", "stops", "middle", "gain", "format", "size",
                           "response", "metal", "threads"},
                          {"list", "pause", "merge", "makie"});
  if (!args) return fail(args.error());
  if (args->flag("list")) return list();
  const auto start = std::chrono::steady_clock::now();
  auto options = read_capture_options(command, *args);
  if (!options) return fail(options.error());
  const CaptureOptions& o = *options;

  auto shots = take_brackets(command, o);
  if (!shots) return fail(shots.error());
  std::printf("%s: %zu brackets, %zu shots in %.3f s\n", command.c_str(), o.subjects().size(), *shots, since(start));
  if (!o.merge) return 0;

  ThreadPool pool(static_cast<unsigned>(o.threads));
  auto radiance = merge_brackets(command, o, pool);
  if (!radiance) return fail(radiance.error());
  if (!o.makie) {
    std::printf("%s: done in %.3f s\n", command.c_str(), since(start));
    return 0;
  }
  if (Status s = write_makie_texture(command, o, *radiance, pool, start); !s) return fail(s.error());
  return 0;
}

}  // namespace urushi::cli
