#include "kiosk/urushi/exhibit_view.h"

#include "core/base/quote.h"
#include "core/exhibit/builtin.h"
#include "core/exhibit/load.h"
#include "core/exhibit/parse.h"
#include "core/room/environment_map.h"
#include "kiosk/urushi/spheremap_command.h"

namespace urushi::cli {

const std::set<std::string>& exhibit_view_option_names() {
  static const std::set<std::string> names = {"exhibit",
                                              "lights",
                                              "room-lights",
                                              "yaw",
                                              "pitch",
                                              "distance",
                                              "light-yaw",
                                              "light-pitch",
                                              "environment",
                                              "environment-rotation",
                                              "environment-intensity",
                                              "environment-samples"};
  return names;
}

Result<std::unique_ptr<ExhibitScene>> load_exhibit_scene(const Args& args, ThreadPool& pool) {
  const std::string file = args.text("exhibit").value_or("builtin");
  Result<Exhibit> exhibit = file == "builtin" ? Result<Exhibit>(builtin_exhibit()) : read_exhibit(file);
  if (!exhibit) return exhibit.error();
  if (auto level = args.text("quality")) {
    const auto named = quality_level_named(*level);
    if (!named) return args.error("quality", "expects low, medium or high, got " + quote_token(*level));
    exhibit->quality = at_level(exhibit->quality, *named);
  }
  if (args.text("lights") || args.text("room-lights")) {
    exhibit->lights.clear();
    for (const char* option : {"lights", "room-lights"}) {
      const auto text = args.text(option);
      if (!text) continue;
      auto lights = parse_light_list(*text);
      if (!lights) return args.error(option, lights.error().message);
      for (const SphereLight& s : *lights) {
        const bool point = s.kind == SphereLight::Kind::kPoint;
        if (!point && !(glm::length(s.direction) > 0.0f)) return args.error(option, "has a light of zero direction");
        if (!(s.intensity > 0.0f) || !(glm::all(glm::greaterThanEqual(s.colour, glm::vec3(0.0f)))))
          return args.error(option, "needs a positive intensity and a non-negative colour for every light");
        if (point && !(s.falloff.x >= 0.0f && s.falloff.y >= 0.0f && s.falloff.z >= 0.0f &&
                       s.falloff.x + s.falloff.y + s.falloff.z > 0.0f))
          return args.error(option, "has a point light whose falloff kc, kl, kq is negative or all zero");
        ExhibitLight l;
        l.kind = s.kind == SphereLight::Kind::kPoint ? ExhibitLight::Kind::kPoint : ExhibitLight::Kind::kDirectional;
        l.frame = std::string(option) == "lights" ? ExhibitLight::Frame::kCamera : ExhibitLight::Frame::kRoom;
        l.direction = s.direction;
        l.position = s.position;
        l.colour = s.colour;
        l.intensity = s.intensity;
        l.falloff = s.falloff;
        exhibit->lights.push_back(l);
      }
    }
    if (exhibit->lights.size() > static_cast<std::size_t>(kMaxLights))
      return args.error("lights", "at most " + std::to_string(kMaxLights) + " lights in all");
  }
  if (const auto env = args.text("environment")) {
    if (*env == "none") {
      exhibit->environment = {};
    } else {
      std::error_code ec;
      if (!is_builtin_environment(*env) && !std::filesystem::is_regular_file(*env, ec))
        return args.error("environment", "no such file '" + *env + "' (or \"gallery\", \"studio\", \"none\")");
      exhibit->environment.file = *env;
    }
  }
  auto rotation = args.number("environment-rotation", exhibit->environment.rotation_deg, -360.0f, 360.0f);
  if (!rotation) return rotation.error();
  auto intensity = args.number("environment-intensity", exhibit->environment.intensity, 1e-3f, 100.0f);
  if (!intensity) return intensity.error();
  exhibit->environment.rotation_deg = *rotation;
  exhibit->environment.intensity = *intensity;
  auto loaded = load_exhibit(*exhibit);
  if (!loaded) return loaded.error();
  return ExhibitScene::make(std::move(*loaded), pool);
}

Result<Pose> read_pose(const Args& args, const ExhibitScene& scene) {
  const InteractionSettings settings = scene.interaction_settings();
  const PoseLimits& limits = settings.limits;
  Pose pose = settings.home;
  auto yaw = args.number("yaw", static_cast<float>(pose.yaw),
                         limits.yaw_limited ? static_cast<float>(limits.min_yaw) : -360.0f,
                         limits.yaw_limited ? static_cast<float>(limits.max_yaw) : 360.0f);
  if (!yaw) return yaw.error();
  auto pitch = args.number("pitch", static_cast<float>(pose.pitch), static_cast<float>(limits.min_pitch),
                           static_cast<float>(limits.max_pitch));
  if (!pitch) return pitch.error();
  auto distance = args.number("distance", static_cast<float>(pose.distance), static_cast<float>(limits.min_distance),
                              static_cast<float>(limits.max_distance));
  if (!distance) return distance.error();
  auto light_yaw = args.number("light-yaw", 0.0f, -static_cast<float>(limits.max_light_yaw),
                               static_cast<float>(limits.max_light_yaw));
  if (!light_yaw) return light_yaw.error();
  auto light_pitch = args.number("light-pitch", 0.0f, static_cast<float>(limits.min_light_pitch),
                                 static_cast<float>(limits.max_light_pitch));
  if (!light_pitch) return light_pitch.error();
  pose.yaw = *yaw;
  pose.pitch = *pitch;
  pose.distance = *distance;
  pose.light_yaw = *light_yaw;
  pose.light_pitch = *light_pitch;
  return pose;
}

const std::set<std::string>& trace_flag_names() {
  static const std::set<std::string> names = {"no-shadows",         "no-coat-transmission", "distant-lights",
                                              "sphere-map-shading", "kiosk-model",          "mirrors",
                                              "all-mirrors"};
  return names;
}

const char* const kTraceFlagsUsage =
    "  --no-shadows          no shadow rays: every light reaches every point facing it\n"
    "  --no-coat-transmission  the urushi lit without the coat's 1 - F\n"
    "  --distant-lights      point lights seen from the camera's target, as the sphere maps see them\n"
    "  --sphere-map-shading  the metal and the coat looked up as a sphere map holds them (distant viewer)\n"
    "  --kiosk-model         all four: the paper's one pass (the kiosk at --quality low), per sample\n"
    "  --mirrors             a mirror piece's coat mirrors the pieces (one bounce off its GGX lobe), as the\n"
    "                        kiosk's reflections draw them; --all-mirrors: every piece's coat\n"
    "  --environment-samples N  directions drawn from the environment per sample, by its power (default 8)\n";

Result<TraceOptions> read_trace_options(const Args& args) {
  TraceOptions o;
  auto spp = args.integer("spp", 16, 1, kMaxSamplesPerPixel);
  if (!spp) return spp.error();
  o.spp = *spp;
  auto env_samples = args.integer("environment-samples", 8, 1, 1024);
  if (!env_samples) return env_samples.error();
  o.environment_samples = *env_samples;
  const bool all = args.flag("kiosk-model");
  o.shadows = !(all || args.flag("no-shadows"));
  o.coat_transmission = !(all || args.flag("no-coat-transmission"));
  o.distant_lights = all || args.flag("distant-lights");
  o.sphere_map_shading = all || args.flag("sphere-map-shading");
  o.coat_mirror = all                        ? TraceOptions::CoatMirror::kNone
                  : args.flag("all-mirrors") ? TraceOptions::CoatMirror::kEveryPiece
                  : args.flag("mirrors")     ? TraceOptions::CoatMirror::kMirrorPieces
                                             : TraceOptions::CoatMirror::kNone;
  return o;
}

std::string approximations_named(const TraceOptions& o) {
  std::string s;
  if (!o.shadows) s += ", no shadows";
  if (!o.coat_transmission) s += ", no coat T";
  if (o.distant_lights) s += ", distant lights";
  if (o.sphere_map_shading) s += ", sphere-map shading";
  if (o.coat_mirror == TraceOptions::CoatMirror::kMirrorPieces) s += ", mirror pieces mirror";
  if (o.coat_mirror == TraceOptions::CoatMirror::kEveryPiece) s += ", every coat mirrors";
  return s;
}

ImageRgba8 tone_map(const ImageRgbaF& radiance, const ToneMapper& tone) {
  return tone.apply(radiance);
}

}  // namespace urushi::cli
