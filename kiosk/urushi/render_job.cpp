#include "kiosk/urushi/render_job.h"

#include <filesystem>

#include "core/demo/demo_assets.h"
#include "core/geometry/obj.h"
#include "core/geometry/shapes.h"
#include "core/image/image_io.h"
#include "core/raster/setup.h"

namespace urushi::cli {
namespace {

Result<Mesh> load_mesh(const std::string& name) {
  std::filesystem::path path(name);
  if (path.has_extension() || name.find('/') != std::string::npos) return load_obj(path);
  return make_builtin_shape(name);
}

Status load_texture(const std::string& path, Texture& texture) {
  auto image = read_image_rgba8(path);
  if (!image) {
    auto hdr = read_image_float(path);  // an OpenEXR sphere map stays in float
    if (!hdr) return image.error();
    auto t = Texture::from_image(*hdr, true, path);
    if (!t) return t.error();
    texture = std::move(*t);
    return {};
  }
  auto t = Texture::from_image(*image, true, path);
  if (!t) return t.error();
  texture = std::move(*t);
  return {};
}

}  // namespace

const std::set<std::string>& render_option_names() {
  static const std::set<std::string> names = {"mesh", "texture", "spheremap", "size", "eye", "target", "up",
                                              "fov", "yaw", "pitch", "filter", "background", "threads", "out",
                                              "frames", "warmup"};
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
    if (*f == "nearest") o.filter = Filter::kNearest;
    else if (*f == "bilinear") o.filter = Filter::kLinear;
    else if (*f == "trilinear") o.filter = Filter::kLinearMipmapLinear;
    else return args.error("filter", "expects nearest, bilinear or trilinear, got '" + *f + "'");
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
  return o;
}

Status prepare_scene(const RenderOptions& o, Scene& scene) {
  auto mesh = load_mesh(o.mesh);
  if (!mesh) return mesh.error();
  scene.mesh = std::move(*mesh);

  if (o.texture.empty()) {
    auto t = Texture::from_image(make_demo_makie_texture(o.texture_size), true, "built-in makie texture");
    if (!t) return t.error();
    scene.texture = std::move(*t);
  } else if (Status s = load_texture(o.texture, scene.texture); !s) {
    return s;
  }
  if (o.spheremap.empty()) {
    auto t = Texture::from_image(make_demo_sphere_map(o.spheremap_size, {-0.45f, 0.6f, 0.65f}), true,
                                 "built-in sphere map");
    if (!t) return t.error();
    scene.spheremap = std::move(*t);
  } else if (o.spheremap != "none") {
    if (Status s = load_texture(o.spheremap, scene.spheremap); !s) return s;
  }

  auto [lo, hi] = bounds(scene.mesh);
  glm::vec3 centre = 0.5f * (lo + hi);
  float radius = 0.5f * glm::length(hi - lo);
  scene.view.target = o.target.value_or(centre);
  scene.view.eye = o.eye.value_or(centre + glm::normalize(glm::vec3(0.0f, 0.55f, 1.0f)) * radius * 2.9f);
  scene.view.up = o.up;
  scene.view.fov_y_degrees = o.fov;
  scene.view.yaw_degrees = o.yaw;
  scene.view.pitch_degrees = o.pitch;
  fit_depth_range(scene.view, centre, radius);
  scene.width = o.width;
  scene.height = o.height;
  scene.background = o.background;

  DrawState& s = scene.state;
  s = DrawState{};
  s.model_view = model_view_matrix(scene.view);
  s.projection = projection_matrix(scene.view, o.width, o.height);
  s.normalize = true;
  s.depth_test = true;
  s.depth_func = DepthFunc::kLess;
  s.cull = o.cull ? CullFace::kBack : CullFace::kNone;
  if (o.light) {
    s.lighting.enabled = true;
    s.lighting.model_ambient = {0.25f, 0.25f, 0.25f, 1.0f};
    s.lighting.material.ambient = {1, 1, 1, 1};
    s.lighting.material.diffuse = {0.85f, 0.85f, 0.85f, 1.0f};
    Light light;
    light.position = glm::vec4(glm::normalize(glm::vec3(-0.45f, 0.6f, 0.65f)), 0.0f);
    s.lighting.lights.push_back(light);
  }
  TextureUnit& residual = s.units[0];
  residual.texture = &scene.texture;
  residual.env = o.light ? TexEnv::kModulate : TexEnv::kReplace;
  residual.filter = o.filter;
  if (!scene.spheremap.empty()) {
    TextureUnit& metal = s.units[1];
    metal.texture = &scene.spheremap;
    metal.env = TexEnv::kCombineInterpolate;
    metal.texgen = TexGen::kSphereMap;
    metal.filter = o.filter;
    metal.wrap_s = metal.wrap_t = Wrap::kClampToEdge;
  }
  return {};
}

void render_scene(Rasterizer& rasterizer, const Scene& scene, Framebuffer& target) {
  rasterizer.clear(target, scene.background, 1.0f);
  rasterizer.draw(scene.mesh, scene.state, target);
}

ImageRgba8 to_picture(const Framebuffer& framebuffer) {
  return opaque(framebuffer.to_image());
}

}  // namespace urushi::cli
