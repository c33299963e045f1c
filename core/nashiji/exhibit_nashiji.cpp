#include "core/nashiji/exhibit_nashiji.h"

#include <glm/gtc/matrix_transform.hpp>
#include <string>

#include "core/brdf/presets.h"
#include "core/exhibit/parse.h"
#include "core/nashiji/coat_file.h"

namespace urushi {
namespace {

// An inline coat's errors come from parse_nashiji as "<exhibit>: <key>: ...": the key is the coat's, and the
// user wrote it under pieces[i].nashiji.
Error under_key(const Error& e, const std::string& file, const std::string& key) {
  const std::string prefix = file + ": ";
  if (e.message.rfind(prefix, 0) != 0) return Error{prefix + key + ": " + e.message};
  return Error{prefix + key + "." + e.message.substr(prefix.size())};
}

// The makie texture's alpha, the metal's coverage p, as a motif (rows top-down, as the file's).
std::shared_ptr<const ImageRgbaF> coverage_of(const ImageRgba8& texture) {
  auto image = std::make_shared<ImageRgbaF>(texture.width(), texture.height());
  for (int y = 0; y < texture.height(); ++y)
    for (int x = 0; x < texture.width(); ++x) image->at(x, y) = {0.0f, 0.0f, 0.0f, texture.at(x, y).a / 255.0f};
  return image;
}

}  // namespace

Result<NashijiExhibit> nashiji_exhibit(const LoadedExhibit& loaded) {
  const Exhibit& e = loaded.exhibit;
  const std::string file = e.source.empty() ? std::string("built-in exhibit") : e.source.string();
  NashijiExhibit out;
  out.exhibit = e;
  NashijiScene& scene = out.scene;
  scene.target = e.camera.target;
  scene.fov_deg = e.camera.fov_deg;
  scene.pitch_deg = e.camera.home_pitch_deg;
  scene.distance = e.camera.home_distance;
  out.home_yaw_deg = e.camera.home_yaw_deg;

  for (std::size_t i = 0; i < e.pieces.size(); ++i) {
    const Piece& piece = e.pieces[i];
    if (!piece.has_nashiji()) continue;
    const std::string key = "pieces[" + std::to_string(i) + "]";
    Result<NashijiDescription> description =
        !piece.nashiji_file.empty() ? read_nashiji(piece.nashiji_file) : parse_nashiji(piece.nashiji_inline, e.source);
    if (!description) {
      if (!piece.nashiji_file.empty()) return Error{file + ": " + key + ".nashiji: " + description.error().message};
      return under_key(description.error(), e.source.string(), key + ".nashiji");
    }
    NashijiSurface surface;
    // The chart's errors (a mesh without UVs) name the piece's mesh.
    surface.name =
        file + ": " + key + (piece.shape.empty() ? ".mesh: " + piece.mesh.string() : ".shape: " + piece.shape);
    surface.mesh = loaded.pieces[i].mesh;
    surface.model = loaded.pieces[i].model;
    surface.coat = description->coat;
    if (description->motif) {
      surface.motif = description->motif;
      auto metal = make_preset(description->motif_brdf);
      if (!metal) return Error{file + ": " + key + ".nashiji: panel.motif_brdf: " + metal.error().message};
      surface.motif_metal = *metal;
    } else if (loaded.pieces[i].texture) {
      surface.motif = coverage_of(*loaded.pieces[i].texture);
      surface.motif_metal = loaded.pieces[i].brdf;
    }
    // The chart is checked now, before any flake is made, so that a mesh without UVs fails with the file.
    if (auto chart = SurfaceChart::make(*surface.mesh, surface.model, surface.name); !chart) return chart.error();
    scene.surfaces.push_back(std::move(surface));
  }
  if (scene.surfaces.empty())
    return Error{file + ": pieces: no piece has a nashiji coat (give one a \"nashiji\" coat file or object)"};

  // The lights; those fixed to the camera where the home pose puts them.
  const glm::mat4 home = nashiji_view(scene, out.home_yaw_deg, scene.pitch_deg, scene.distance);
  const glm::mat4 camera_to_room = glm::inverse(home);
  for (const ExhibitLight& l : e.lights) {
    TraceLight t;
    const bool camera = l.frame == ExhibitLight::Frame::kCamera;
    if (l.kind == ExhibitLight::Kind::kDirectional) {
      t.kind = TraceLight::Kind::kDirectional;
      t.direction = glm::normalize(camera ? glm::vec3(camera_to_room * glm::vec4(l.direction, 0.0f)) : l.direction);
    } else {
      t.kind = TraceLight::Kind::kPoint;
      t.position = camera ? glm::vec3(camera_to_room * glm::vec4(l.position, 1.0f)) : l.position;
      t.falloff = l.falloff;
    }
    t.irradiance = Rgb(l.colour) * l.intensity;
    scene.lights.push_back(t);
  }
  return out;
}

Result<NashijiExhibit> read_nashiji_exhibit(const std::filesystem::path& file) {
  auto exhibit = read_exhibit(file);
  if (!exhibit) return exhibit.error();
  auto loaded = load_exhibit(*exhibit);
  if (!loaded) return loaded.error();
  return nashiji_exhibit(*loaded);
}

}  // namespace urushi
