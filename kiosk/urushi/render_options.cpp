#include "kiosk/urushi/render_options.h"

#include "core/raster/setup.h"
#include "kiosk/common/budgets.h"

namespace urushi::cli {

const std::set<std::string>& render_option_names() {
  static const std::set<std::string> names = {
      "mesh",   "texture", "spheremap",        "size",          "eye",     "target",     "up",      "fov",
      "yaw",    "pitch",   "filter",           "anisotropy",    "samples", "background", "threads", "out",
      "frames", "warmup",  "memory-budget-mb", "max-megapixels"};
  return names;
}

const std::set<std::string>& render_flag_names() {
  static const std::set<std::string> names = {"cull", "light"};
  return names;
}

Result<RenderOptions> read_render_options(const Args& args) {
  RenderOptions o;
  if (auto v = args.text("mesh")) o.mesh = *v;
  if (auto v = args.text("texture")) o.texture = *v;
  if (auto v = args.text("spheremap")) o.spheremap = *v;
  auto size = args.size("size", {o.width, o.height}, kMaxViewport);
  if (!size) return size.error();
  o.width = size->x;
  o.height = size->y;
  if (args.text("eye")) {
    auto v = args.vec3("eye", {});
    if (!v) return v.error();
    o.eye = *v;
  }
  if (args.text("target")) {
    auto v = args.vec3("target", {});
    if (!v) return v.error();
    o.target = *v;
  }
  auto up = args.vec3("up", o.up);
  if (!up) return up.error();
  if (glm::length(*up) == 0.0f) return args.error("up", "must not be zero");
  o.up = *up;
  auto fov = args.number("fov", o.fov, 1.0f, 170.0f);
  auto yaw = args.number("yaw", o.yaw, -3600.0f, 3600.0f);
  auto pitch = args.number("pitch", o.pitch, -3600.0f, 3600.0f);
  if (!fov) return fov.error();
  if (!yaw) return yaw.error();
  if (!pitch) return pitch.error();
  o.fov = *fov;
  o.yaw = *yaw;
  o.pitch = *pitch;
  if (auto f = args.text("filter")) {
    if (*f == "nearest")
      o.filter = Filter::kNearest;
    else if (*f == "bilinear")
      o.filter = Filter::kLinear;
    else if (*f == "trilinear")
      o.filter = Filter::kLinearMipmapLinear;
    else
      return args.error("filter", "expects nearest, bilinear or trilinear, got '" + *f + "'");
  }
  if (auto n = args.text("anisotropy")) {
    if (*n == "1" || *n == "2" || *n == "4" || *n == "8" || *n == "16")
      o.anisotropy = std::stoi(*n);
    else
      return args.error("anisotropy", "expects 1, 2, 4, 8 or 16, got '" + *n + "'");
  }
  if (auto v = args.text("samples")) {
    if (*v == "1" || *v == "4")
      o.samples = *v == "1" ? 1 : 4;
    else
      return args.error("samples", "expects 1 or 4 (samples per pixel), got '" + *v + "'");
  }
  auto bg = args.vec3("background", {o.background.r, o.background.g, o.background.b});
  if (!bg) return bg.error();
  for (int i = 0; i < 3; ++i)
    if ((*bg)[i] < 0.0f || (*bg)[i] > 1.0f) return args.error("background", "components must be in [0, 1]");
  o.background = {bg->r, bg->g, bg->b, 1.0f};
  o.cull = args.flag("cull");
  o.light = args.flag("light");
  auto threads = args.integer("threads", 0, 0, 256);
  auto frames = args.integer("frames", 0, 0, 1000000);
  auto warmup = args.integer("warmup", 0, 0, 1000000);
  if (!threads) return threads.error();
  if (!frames) return frames.error();
  if (!warmup) return warmup.error();
  o.threads = *threads;
  o.frames = *frames;
  o.warmup = *warmup;
  if (auto v = args.text("out")) o.out = *v;
  auto max_pixels = pixel_budget_option(args);
  if (!max_pixels) return max_pixels.error();
  o.max_pixels = *max_pixels;
  return o;
}

}  // namespace urushi::cli
