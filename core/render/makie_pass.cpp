#include "core/render/makie_pass.h"

#include <cstdio>
#include <filesystem>
#include <string>

#include "core/demo/demo_assets.h"
#include "core/geometry/obj.h"
#include "core/geometry/shapes.h"
#include "core/image/image_io.h"
#include "core/raster/setup.h"

namespace urushi {
namespace {

Result<Mesh> load_mesh(const std::string& name) {
  std::filesystem::path path(name);
  if (path.has_extension() || name.find('/') != std::string::npos) return load_obj(path);
  return make_builtin_shape(name);
}

Status load_texture(const std::string& path, std::int64_t max_pixels, Texture& texture) {
  auto format = detect_image_format(path);
  if (!format) return format.error();
  if (*format == ImageFormat::OpenExr) {
    // An OpenEXR sphere map stays in float, and a broken one is told by the EXR reader: truncated, not an image.
    auto hdr = read_image_float(path, max_pixels);
    if (!hdr) return hdr.error();
    auto t = Texture::from_image(*hdr, true, path);
    if (!t) return t.error();
    texture = std::move(*t);
    return {};
  }
  auto image = read_image_rgba8(path, max_pixels);
  if (!image) return image.error();
  auto t = Texture::from_image(*image, true, path);
  if (!t) return t.error();
  texture = std::move(*t);
  return {};
}

std::string shown(glm::vec3 v) {
  char text[96];
  std::snprintf(text, sizeof text, "%g,%g,%g", v.x, v.y, v.z);
  return text;
}

// gluLookAt divides by |target - eye| and by |view x up|: either zero makes every matrix NaN, which the
// rasterizer draws as nothing and the tracer first meets as a light's direction, so it is said here, in words.
// Below a sine of 1e-4 (0.006 degrees) between up and the view the picture's roll rests on float rounding.
Status check_camera(const ViewSpec& view) {
  const glm::vec3 forward = view.target - view.eye;
  if (!(glm::length(forward) > 0.0f))
    return Error{"camera: the eye " + shown(view.eye) + " is at the target: the camera looks nowhere"};
  if (!(glm::length(glm::cross(glm::normalize(forward), glm::normalize(view.up))) > 1e-4f))
    return Error{"camera: up " + shown(view.up) + " is along the view from " + shown(view.eye) + " to " +
                 shown(view.target) + ": the camera has no up"};
  return {};
}

}  // namespace

Status prepare_makie_pass(const MakiePassOptions& o, MakiePass& pass) {
  auto mesh = load_mesh(o.mesh);
  if (!mesh) return mesh.error();
  pass.mesh = std::move(*mesh);

  if (o.texture.empty()) {
    auto t = Texture::from_image(make_demo_makie_texture(o.texture_size), true, "built-in makie texture");
    if (!t) return t.error();
    pass.texture = std::move(*t);
  } else if (Status s = load_texture(o.texture, o.max_pixels, pass.texture); !s) {
    return s;
  }
  if (o.spheremap.empty()) {
    auto t =
        Texture::from_image(make_demo_sphere_map(o.spheremap_size, {-0.45f, 0.6f, 0.65f}), true, "built-in sphere map");
    if (!t) return t.error();
    pass.spheremap = std::move(*t);
  } else if (o.spheremap != "none") {
    if (Status s = load_texture(o.spheremap, o.max_pixels, pass.spheremap); !s) return s;
  }

  auto [lo, hi] = bounds(pass.mesh);
  glm::vec3 centre = 0.5f * (lo + hi);
  float radius = 0.5f * glm::length(hi - lo);
  pass.view.target = o.target.value_or(centre);
  pass.view.eye = o.eye.value_or(centre + glm::normalize(glm::vec3(0.0f, 0.55f, 1.0f)) * radius * 2.9f);
  pass.view.up = o.up;
  pass.view.fov_y_degrees = o.fov;
  pass.view.yaw_degrees = o.yaw;
  pass.view.pitch_degrees = o.pitch;
  if (Status s = check_camera(pass.view); !s) return s;
  fit_depth_range(pass.view, centre, radius);
  pass.width = o.width;
  pass.height = o.height;
  pass.samples = Framebuffer::is_sample_count(o.samples) ? o.samples : 1;
  pass.background = o.background;

  DrawState& s = pass.state;
  s = DrawState{};
  s.model_view = model_view_matrix(pass.view);
  s.projection = projection_matrix(pass.view, o.width, o.height);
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
  residual.texture = &pass.texture;
  residual.env = o.light ? TexEnv::kModulate : TexEnv::kReplace;
  residual.filter = o.filter;
  residual.max_anisotropy = o.anisotropy;
  if (!pass.spheremap.empty()) {
    TextureUnit& metal = s.units[1];
    metal.texture = &pass.spheremap;
    metal.env = TexEnv::kCombineInterpolate;
    metal.texgen = TexGen::kSphereMap;
    metal.filter = o.filter;
    metal.wrap_s = metal.wrap_t = Wrap::kClampToEdge;
  }
  return {};
}

Framebuffer make_target(const MakiePass& pass) {
  return Framebuffer(pass.width, pass.height, Framebuffer::Format::kRgba8, pass.samples);
}

void draw_makie_pass(Rasterizer& rasterizer, const MakiePass& pass, Framebuffer& target) {
  rasterizer.clear(target, pass.background, 1.0f);
  rasterizer.draw(pass.mesh, pass.state, target);
}

ImageRgba8 to_picture(const Framebuffer& framebuffer) {
  return opaque(framebuffer.to_image());
}

}  // namespace urushi
