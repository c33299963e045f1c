#include "core/exhibit/parse.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/base/quote.h"
#include "core/base/read_file.h"
#include "core/brdf/presets.h"
#include "core/exhibit/image_header.h"
#include "core/json/json_reader.h"

namespace urushi {
namespace {

// Exhibit files name the members of a triple and of a pair so in every message.
const std::string kXyz = "[x, y, z]", kPair = "[a, b]";

// ---- the schema -------------------------------------------------------------------------------------------

const std::vector<std::string> kTopKeys = {"format",  "title",  "caption",     "pieces",   "coat",
                                           "lights",  "camera", "background",  "exposure", "tone_mapping",
                                           "attract", "kiosk",  "environment", "quality"};
const std::vector<std::string> kPieceKeys = {"name",    "shape",  "mesh", "position", "rotation", "scale",
                                             "texture", "urushi", "brdf", "nashiji",  "mirror"};
const std::vector<std::string> kCoatKeys = {"ior", "strength", "tint"};
const std::vector<std::string> kLightKeys = {"type",   "fixed_to",  "direction", "position",
                                             "colour", "intensity", "falloff"};
const std::vector<std::string> kCameraKeys = {"fov", "target", "home", "yaw_limits", "pitch_limits", "distance_limits"};
const std::vector<std::string> kHomeKeys = {"yaw", "pitch", "distance"};
const std::vector<std::string> kAttractKeys = {"turntable_speed", "resume_delay", "spin_ramp", "idle_timeout",
                                               "return_duration"};
const std::vector<std::string> kKioskKeys = {"frame_size", "fullscreen", "frame_time_overlay", "texture_budget_mb",
                                             "quit_chord"};
const std::vector<std::string> kQualityKeys = {
    "level",           "samples",          "anisotropy",         "shadows",
    "shadow_map_size", "shadow_lights",    "coat_transmittance", "target_fps",
    "adaptive",        "shadow_min_share", "reflections"};
const std::vector<std::string> kShadowLights = {"key", "every"};
const std::vector<std::string> kQualityLevels = {"low", "medium", "high"};
const std::vector<std::string> kEnvironmentKeys = {"file", "rotation", "intensity"};
// The environments core/room makes itself; any other name is an OpenEXR file (a file called so is "./gallery").
const std::vector<std::string> kBuiltinEnvironments = {"gallery", "studio"};
const std::vector<std::string> kToneNames = {"aces", "reinhard", "none"};
const std::vector<std::string> kLightTypes = {"directional", "point"};
const std::vector<std::string> kLightFrames = {"room", "camera"};

constexpr std::size_t kMaxPieces = 64;
constexpr std::size_t kTitleBytes = 200, kCaptionBytes = 2000, kNameBytes = 100;

void read_placement(JsonReader& r, const Json* o, const std::string& path, Placement& p) {
  r.numbers(o, path, "position", {-100.0, 100.0}, p.position, kXyz);
  r.numbers(o, path, "rotation", {-360.0, 360.0}, p.rotation_deg, kXyz);
  if (const Json* s = JsonReader::member(o, "scale"); s && s->is_number()) {
    float uniform = 1.0f;
    r.number_value(*s, JsonReader::child(path, "scale"), {1e-4, 1e4}, uniform);
    p.scale = glm::vec3(uniform);
  } else {
    r.numbers(o, path, "scale", {1e-4, 1e4}, p.scale, kXyz);
  }
}

void read_brdf(JsonReader& r, const Json* o, const std::string& path, std::string& out) {
  const Json* v = JsonReader::member(o, "brdf");
  if (!v || r.failed()) return;
  const std::string where = JsonReader::child(path, "brdf");
  if (!v->is_string() || v->get_ref<const std::string&>().empty())
    return r.fail(where, "expected a BRDF preset name or file path, got " + json_described(*v));
  const std::string& s = v->get_ref<const std::string&>();
  const std::vector<std::string> presets = preset_names();
  if (std::find(presets.begin(), presets.end(), s) != presets.end()) {
    out = s;
    return;
  }
  // load_brdf's own rule: a name with no '/' or '.' is meant as a preset, anything else as a file.
  if (s.find_first_of("/.") == std::string::npos) {
    const auto guess = nearest_word(s, presets);
    return r.fail(where, "unknown BRDF preset " + quote_token(s) +
                             (guess ? " (did you mean '" + *guess + "'?)" : " (presets: " + joined(presets) + ")"));
  }
  std::filesystem::path file;
  r.file_value(*v, where, "a BRDF", file);
  out = file.string();
}

void read_piece(JsonReader& r, const Json& value, const std::string& path, std::size_t index, Piece& piece) {
  const Json* o = r.object(value, path, kPieceKeys);
  if (!o) return;
  piece.name = "piece " + std::to_string(index + 1);
  r.text(o, path, "name", kNameBytes, true, piece.name);
  const Json* shape = JsonReader::member(o, "shape");
  const Json* mesh = JsonReader::member(o, "mesh");
  if (shape && mesh) return r.fail(path, "give either 'shape' or 'mesh', not both");
  if (!shape && !mesh) return r.fail(path, "missing 'shape' (a built-in shape) or 'mesh' (an OBJ file)");
  if (shape) {
    std::vector<std::string> names = exhibit_shape_names();
    int which = 0;
    r.choice(o, path, "shape", names, which);
    piece.shape = names[static_cast<std::size_t>(which)];
  } else {
    r.file_value(*mesh, JsonReader::child(path, "mesh"), "an OBJ", piece.mesh);
  }
  read_placement(r, o, path, piece.placement);
  if (const Json* t = JsonReader::member(o, "texture")) {
    const std::string where = JsonReader::child(path, "texture");
    if (t->is_string() && *t == "builtin")
      piece.texture = TextureKind::kBuiltin;
    else if (t->is_string() && *t == "none")
      piece.texture = TextureKind::kNone;
    else if (!t->is_string())
      r.fail(where, "expected \"builtin\", \"none\" or a PNG/JPEG path, got " + json_described(*t));
    else {
      piece.texture = TextureKind::kFile;
      r.file_value(*t, where, "a texture", piece.texture_file);
    }
  }
  r.colour(o, path, "urushi", piece.urushi, kXyz);
  read_brdf(r, o, path, piece.brdf);
  r.boolean(o, path, "mirror", piece.mirror);
  // The coat itself is read by core/nashiji, which the exhibit does not link: here only that it is a file
  // that exists or an object.
  if (const Json* n = JsonReader::member(o, "nashiji"); n && !r.failed()) {
    const std::string where = JsonReader::child(path, "nashiji");
    if (n->is_object())
      piece.nashiji_inline = n->dump();
    else if (n->is_string())
      r.file_value(*n, where, "a nashiji coat", piece.nashiji_file);
    else
      r.fail(where,
             "expected a nashiji coat file (docs/nashiji_file.md) or a coat object {...}, got " + json_described(*n));
  }
}

void read_light(JsonReader& r, const Json& value, const std::string& path, ExhibitLight& light) {
  const Json* o = r.object(value, path, kLightKeys);
  if (!o) return;
  if (!JsonReader::member(o, "type")) return r.fail(path, "missing 'type' (directional or point)");
  int kind = 0, frame = 0;
  r.choice(o, path, "type", kLightTypes, kind);
  r.choice(o, path, "fixed_to", kLightFrames, frame);
  light.kind = kind == 0 ? ExhibitLight::Kind::kDirectional : ExhibitLight::Kind::kPoint;
  light.frame = frame == 0 ? ExhibitLight::Frame::kRoom : ExhibitLight::Frame::kCamera;
  const bool directional = light.kind == ExhibitLight::Kind::kDirectional;
  if (directional && (JsonReader::member(o, "position") || JsonReader::member(o, "falloff")))
    return r.fail(JsonReader::child(path, JsonReader::member(o, "position") ? "position" : "falloff"),
                  "a directional light has a direction, not a position or falloff");
  if (!directional && JsonReader::member(o, "direction"))
    return r.fail(JsonReader::child(path, "direction"), "a point light has a position, not a direction");
  r.numbers(o, path, "direction", {-1e3, 1e3}, light.direction, kXyz);
  if (!r.failed() && glm::length(light.direction) < 1e-6f)
    return r.fail(JsonReader::child(path, "direction"), "must not be zero");
  r.numbers(o, path, "position", {-1e3, 1e3}, light.position, kXyz);
  r.colour(o, path, "colour", light.colour, kXyz);
  r.number(o, path, "intensity", {0.0, 1000.0}, light.intensity);
  if (!r.failed() && !(light.intensity > 0.0f))
    return r.fail(JsonReader::child(path, "intensity"), "must be more than 0");
  r.numbers(o, path, "falloff", {0.0, 1e3}, light.falloff, kXyz);
  if (!r.failed() && !(light.falloff.x > 0.0f))
    return r.fail(JsonReader::child(path, "falloff"), "the constant term kc must be more than 0");
  if (!r.failed() && !directional && glm::length(light.position) < 1e-3f)
    return r.fail(JsonReader::child(path, "position"), "a point light cannot sit at the origin, where the piece is");
}

void read_limits(JsonReader& r, const Json* o, const std::string& path, const std::string& key, double min, double max,
                 glm::vec2& out) {
  r.numbers(o, path, key, {min, max}, out, kPair);
  if (!r.failed() && out.x > out.y) r.fail(JsonReader::child(path, key), "the first limit is above the second");
}

void within(JsonReader& r, const std::string& path, float value, glm::vec2 limits, const std::string& limit_key) {
  if (!r.failed() && (value < limits.x || value > limits.y))
    r.fail(path, number_text(value) + " is outside " + limit_key + " [" + number_text(limits.x) + ", " +
                     number_text(limits.y) + "]");
}

void read_camera(JsonReader& r, const Json& value, const std::string& path, Camera& c) {
  const Json* o = r.object(value, path, kCameraKeys);
  if (!o) return;
  r.number(o, path, "fov", {5.0, 120.0}, c.fov_deg);
  r.numbers(o, path, "target", {-100.0, 100.0}, c.target, kXyz);
  read_limits(r, o, path, "yaw_limits", -180.0, 180.0, c.yaw_limits_deg);
  read_limits(r, o, path, "pitch_limits", -89.0, 89.0, c.pitch_limits_deg);
  read_limits(r, o, path, "distance_limits", 0.01, 100.0, c.distance_limits);
  const std::string home_path = JsonReader::child(path, "home");
  if (const Json* h = JsonReader::member(o, "home"); h && (h = r.object(*h, home_path, kHomeKeys))) {
    r.number(h, home_path, "yaw", {-180.0, 180.0}, c.home_yaw_deg);
    r.number(h, home_path, "pitch", {-89.0, 89.0}, c.home_pitch_deg);
    r.number(h, home_path, "distance", {0.01, 100.0}, c.home_distance);
  }
  within(r, home_path + ".yaw", c.home_yaw_deg, c.yaw_limits_deg, path + ".yaw_limits");
  within(r, home_path + ".pitch", c.home_pitch_deg, c.pitch_limits_deg, path + ".pitch_limits");
  within(r, home_path + ".distance", c.home_distance, c.distance_limits, path + ".distance_limits");
}

void read_attract(JsonReader& r, const Json& value, const std::string& path, Attract& a) {
  const Json* o = r.object(value, path, kAttractKeys);
  if (!o) return;
  r.number(o, path, "turntable_speed", {-90.0, 90.0}, a.turntable_speed_deg_s);
  r.number(o, path, "resume_delay", {0.0, 600.0}, a.resume_delay_s);
  r.number(o, path, "spin_ramp", {0.0, 30.0}, a.spin_ramp_s);
  r.number(o, path, "idle_timeout", {1.0, 3600.0}, a.idle_timeout_s);
  r.number(o, path, "return_duration", {0.0, 30.0}, a.return_duration_s);
}

const std::vector<std::string> kChordKeys = [] {
  std::vector<std::string> keys;
  for (char c = 'a'; c <= 'z'; ++c) keys.emplace_back(1, c);
  for (char c = '0'; c <= '9'; ++c) keys.emplace_back(1, c);
  keys.emplace_back("escape");
  for (int f = 1; f <= 12; ++f) keys.push_back(std::string(1, 'f').append(std::to_string(f)));
  return keys;
}();

// "ctrl+alt+shift+q": modifiers and one key, in any case. At least two modifiers, so that a visitor mashing a
// keyboard (or a cleaner leaning on one) cannot leave the kiosk.
void read_chord(JsonReader& r, const Json* o, const std::string& path, KeyChord& chord) {
  const Json* v = JsonReader::member(o, "quit_chord");
  if (!v || r.failed()) return;
  const std::string where = JsonReader::child(path, "quit_chord");
  if (!v->is_string())
    return r.fail(where, "expected a key chord such as \"ctrl+alt+shift+q\", got " + json_described(*v));
  std::string text = v->get<std::string>();
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, '+');) parts.push_back(part);
  if (parts.empty() || text.back() == '+')
    return r.fail(where, quote_token(v->get<std::string>()) + " has no key after its modifiers");
  KeyChord out{false, false, false, false, parts.back()};
  int modifiers = 0;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    bool* flag = parts[i] == "ctrl" || parts[i] == "control" ? &out.control
                 : parts[i] == "alt"                         ? &out.alt
                 : parts[i] == "shift"                       ? &out.shift
                 : parts[i] == "super"                       ? &out.super
                                                             : nullptr;
    if (!flag) return r.fail(where, quote_token(parts[i]) + " is not a modifier (ctrl, alt, shift, super)");
    if (*flag) return r.fail(where, quote_token(parts[i]) + " appears twice");
    *flag = true;
    ++modifiers;
  }
  if (std::find(kChordKeys.begin(), kChordKeys.end(), out.key) == kChordKeys.end())
    return r.fail(
        where, quote_token(out.key) + " is not a key the chord can end with (a letter, a digit, escape, f1 ... f12)");
  if (modifiers < 2) return r.fail(where, "needs at least two modifiers, so that no visitor can quit by accident");
  chord = out;
}

void read_kiosk(JsonReader& r, const Json& value, const std::string& path, Kiosk& k) {
  const Json* o = r.object(value, path, kKioskKeys);
  if (!o) return;
  if (const Json* size = JsonReader::member(o, "frame_size"); size && !r.failed()) {
    const std::string where = JsonReader::child(path, "frame_size");
    if (!size->is_array() || size->size() != 2)
      return r.fail(where, "expected [width, height] in pixels, got " + json_described(*size));
    r.integer_value((*size)[0], where + "[0]", 64, 7680, k.frame_size.x);
    r.integer_value((*size)[1], where + "[1]", 64, 4320, k.frame_size.y);
  }
  r.boolean(o, path, "fullscreen", k.fullscreen);
  r.boolean(o, path, "frame_time_overlay", k.frame_time_overlay);
  r.integer(o, path, "texture_budget_mb", 1, 16384, k.texture_budget_mb);
  read_chord(r, o, path, k.quit);
}

// A whole number that must be one of `allowed` (the values the rasterizer implements).
void read_one_of(JsonReader& r, const Json* o, const std::string& path, const std::string& key,
                 const std::vector<int>& allowed, int& out) {
  const Json* v = JsonReader::member(o, key);
  if (!v || r.failed()) return;
  const bool whole = v->is_number_integer() || v->is_number_unsigned();
  const long long n = whole ? v->get<long long>() : 0;
  if (!whole || std::find(allowed.begin(), allowed.end(), n) == allowed.end()) {
    std::string list;
    for (std::size_t i = 0; i < allowed.size(); ++i)
      list += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + std::to_string(allowed[i]);
    return r.fail(JsonReader::child(path, key), "must be " + list + ", got " + json_described(*v));
  }
  out = static_cast<int>(n);
}

// The level first, then the keys that override its preset.
void read_quality(JsonReader& r, const Json& value, const std::string& path, Quality& q) {
  const Json* o = r.object(value, path, kQualityKeys);
  if (!o) return;
  int level = static_cast<int>(q.level);
  r.choice(o, path, "level", kQualityLevels, level);
  if (r.failed()) return;
  q = quality_preset(static_cast<QualityLevel>(level));
  read_one_of(r, o, path, "samples", {1, 4}, q.samples);
  read_one_of(r, o, path, "anisotropy", {1, 2, 4, 8, 16}, q.anisotropy);
  r.boolean(o, path, "shadows", q.shadows);
  read_one_of(r, o, path, "shadow_map_size", {512, 1024, 2048, 4096}, q.shadow_map_size);
  int shadow_lights = q.shadow_every_light ? 1 : 0;
  r.choice(o, path, "shadow_lights", kShadowLights, shadow_lights);
  q.shadow_every_light = shadow_lights == 1;
  r.number(o, path, "shadow_min_share", {0.0, 0.5}, q.shadow_min_share);
  r.boolean(o, path, "coat_transmittance", q.coat_transmittance);
  r.boolean(o, path, "reflections", q.reflections);
  r.number(o, path, "target_fps", {10.0, 240.0}, q.target_fps);
  r.boolean(o, path, "adaptive", q.adaptive);
}

void read_environment(JsonReader& r, const Json& value, const std::string& path, Environment& env) {
  const Json* o = r.object(value, path, kEnvironmentKeys);
  if (!o) return;
  const Json* file = JsonReader::member(o, "file");
  const std::string where = JsonReader::child(path, "file");
  if (!file) return r.fail(where, "missing: \"gallery\", \"studio\" or an OpenEXR (.exr) path");
  if (file->is_string() && std::find(kBuiltinEnvironments.begin(), kBuiltinEnvironments.end(),
                                     file->get_ref<const std::string&>()) != kBuiltinEnvironments.end())
    env.file = file->get<std::string>();
  else if (!file->is_string())
    return r.fail(where, "expected \"gallery\", \"studio\" or an OpenEXR (.exr) path, got " + json_described(*file));
  else
    r.file_value(*file, where, "an OpenEXR environment", env.file);
  r.number(o, path, "rotation", {-360.0, 360.0}, env.rotation_deg);
  r.number(o, path, "intensity", {0.0, 100.0}, env.intensity);
  if (!r.failed() && !(env.intensity > 0.0f))
    r.fail(JsonReader::child(path, "intensity"), "must be more than 0 (leave 'environment' out for none)");
}

std::string megabytes(std::uintmax_t bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buffer;
}

// Every distinct texture, from its header, against kMaxTextureSide and the budget; the error is on the piece
// whose texture first takes the total over.
void check_textures(JsonReader& r, const Exhibit& e) {
  const std::uintmax_t budget = static_cast<std::uintmax_t>(e.kiosk.texture_budget_mb) << 20;
  std::map<std::filesystem::path, bool> counted;
  bool builtin_counted = false;
  std::uintmax_t total = 0;
  for (std::size_t i = 0; i < e.pieces.size() && !r.failed(); ++i) {
    const Piece& p = e.pieces[i];
    const std::string where = JsonReader::element("pieces", i) + ".texture";
    glm::ivec2 size(0);
    std::string what;
    if (p.texture == TextureKind::kBuiltin) {
      if (builtin_counted) continue;
      builtin_counted = true;
      size = glm::ivec2(kBuiltinMakieTextureSize);
      what = "the built-in pattern";
    } else if (p.texture == TextureKind::kFile) {
      if (counted[p.texture_file]) continue;
      counted[p.texture_file] = true;
      auto header = read_image_size(p.texture_file);
      if (!header) return r.fail(where, header.error().message);
      size = *header;
      what = quote_token(p.texture_file.filename().string());
      if (size.x > kMaxTextureSide || size.y > kMaxTextureSide)
        return r.fail(where, what + " is " + std::to_string(size.x) + "x" + std::to_string(size.y) +
                                 ", larger than the renderer's " + std::to_string(kMaxTextureSide) + " pixels a side");
    } else {
      continue;
    }
    const std::uintmax_t bytes = texture_bytes(size.x, size.y);
    total += bytes;
    if (total > budget)
      return r.fail(where, what + " (" + std::to_string(size.x) + "x" + std::to_string(size.y) + ", " +
                               megabytes(bytes) + " with mipmaps) brings the textures to " + megabytes(total) +
                               ", over kiosk.texture_budget_mb = " + std::to_string(e.kiosk.texture_budget_mb));
  }
}

}  // namespace

std::uintmax_t texture_bytes(int width, int height) {
  std::uintmax_t bytes = 0;
  for (int w = width, h = height;; w = std::max(1, w / 2), h = std::max(1, h / 2)) {
    bytes += std::uintmax_t{4} * static_cast<std::uintmax_t>(w) * static_cast<std::uintmax_t>(h);
    if (w == 1 && h == 1) break;
  }
  return bytes;
}

Result<Exhibit> parse_exhibit(std::string_view text, const std::filesystem::path& file) {
  Result<Json> doc = parse_json(text, file);
  if (!doc) return doc.error();

  JsonReader r(file, RangeWording::kOutOfRange);
  Exhibit e;
  e.source = file;
  const Json* top = r.document(*doc, "an exhibit", kExhibitFormat, kTopKeys);
  if (!top) return r.error();

  r.text(top, "", "title", kTitleBytes, true, e.title);
  r.text(top, "", "caption", kCaptionBytes, false, e.caption);

  const Json* pieces = JsonReader::member(top, "pieces");
  if (!pieces)
    r.fail("pieces", "missing: an exhibit needs at least one piece");
  else if (r.array_value(*pieces, "pieces", 1, kMaxPieces, "pieces")) {
    e.pieces.resize(pieces->size());
    for (std::size_t i = 0; i < pieces->size(); ++i)
      read_piece(r, (*pieces)[i], JsonReader::element("pieces", i), i, e.pieces[i]);
  }

  if (const Json* coat = r.sub_object(top, "", "coat", kCoatKeys)) {
    r.number(coat, "coat", "ior", {1.0, 3.0}, e.coat.ior);
    r.number(coat, "coat", "strength", {0.0, 1.0}, e.coat.strength);
    r.colour(coat, "coat", "tint", e.coat.tint, kXyz);
  }

  if (!JsonReader::member(top, "lights")) {
    e.lights = default_lights();
  } else if (const Json* lights = r.array(top, "", "lights", 1, kMaxLights, "lights")) {
    e.lights.resize(lights->size());
    for (std::size_t i = 0; i < lights->size(); ++i)
      read_light(r, (*lights)[i], JsonReader::element("lights", i), e.lights[i]);
  }

  if (const Json* camera = JsonReader::member(top, "camera"))
    read_camera(r, *camera, "camera", e.camera);
  else
    read_camera(r, Json::object(), "camera", e.camera);  // the defaults still meet the limits' checks
  r.colour(top, "", "background", e.background, kXyz);
  r.number(top, "", "exposure", {-10.0, 10.0}, e.exposure_ev);
  int tone = 0;
  r.choice(top, "", "tone_mapping", kToneNames, tone);
  e.tone_mapping = static_cast<ToneMapping>(tone);
  if (const Json* attract = JsonReader::member(top, "attract")) read_attract(r, *attract, "attract", e.attract);
  if (!r.failed() && !(e.attract.idle_timeout_s > e.attract.resume_delay_s))
    r.fail("attract.idle_timeout",
           "must be longer than attract.resume_delay (" + number_text(e.attract.resume_delay_s) + " s)");
  if (const Json* kiosk = JsonReader::member(top, "kiosk")) read_kiosk(r, *kiosk, "kiosk", e.kiosk);
  if (const Json* quality = JsonReader::member(top, "quality")) read_quality(r, *quality, "quality", e.quality);
  if (const Json* env = JsonReader::member(top, "environment")) read_environment(r, *env, "environment", e.environment);

  if (!r.failed()) check_textures(r, e);
  if (r.failed()) return r.error();
  return e;
}

Result<Exhibit> read_exhibit(const std::filesystem::path& file) {
  Result<std::string> text = read_input_text(file, kMaxExhibitFileBytes, "an exhibit file");
  if (!text) return text.error();
  return parse_exhibit(*text, file);
}

// ---- writing ----------------------------------------------------------------------------------------------

namespace {

// Whole numbers as integers: an exhibit says "fov": 30, not 30.0.
Json decimal(float v) {
  const double d = shortest_decimal(v);
  if (d == std::floor(d) && std::abs(d) < 1e9) return static_cast<long long>(d);
  return d;
}

Json numbers(const float* v, int n) {
  Json a = Json::array();
  for (int i = 0; i < n; ++i) a.push_back(decimal(v[i]));
  return a;
}
Json numbers(const glm::vec3& v) {
  return numbers(&v[0], 3);
}
Json numbers(const glm::vec2& v) {
  return numbers(&v[0], 2);
}

Json colour(const glm::vec3& c) {
  if (auto hex = exact_srgb_hex(c)) return *hex;
  return numbers(c);
}

std::string path_from(const std::filesystem::path& path, const std::filesystem::path& folder) {
  if (path.empty()) return {};
  const std::filesystem::path rel = path.lexically_relative(folder);
  return (rel.empty() ? path : rel).generic_string();
}

std::string chord_text(const KeyChord& k) {
  std::string s;
  if (k.control) s += "ctrl+";
  if (k.alt) s += "alt+";
  if (k.shift) s += "shift+";
  if (k.super) s += "super+";
  return s + k.key;
}

}  // namespace

std::string exhibit_to_json(const Exhibit& e, const std::filesystem::path& folder) {
  // nlohmann's ordered_json keeps the schema's order, which reads better than alphabetical.
  using Out = nlohmann::ordered_json;
  Out doc;
  doc["format"] = kExhibitFormat;
  doc["title"] = e.title;
  doc["caption"] = e.caption;
  Out pieces = Out::array();
  for (const Piece& p : e.pieces) {
    Out o;
    o["name"] = p.name;
    if (!p.shape.empty())
      o["shape"] = p.shape;
    else
      o["mesh"] = path_from(p.mesh, folder);
    o["position"] = numbers(p.placement.position);
    o["rotation"] = numbers(p.placement.rotation_deg);
    const glm::vec3& s = p.placement.scale;
    o["scale"] = s.x == s.y && s.y == s.z ? Out(decimal(s.x)) : Out(numbers(s));
    o["texture"] = p.texture == TextureKind::kBuiltin ? std::string("builtin")
                   : p.texture == TextureKind::kNone  ? std::string("none")
                                                      : path_from(p.texture_file, folder);
    o["urushi"] = colour(p.urushi);
    const bool is_file = p.brdf.find_first_of("/.") != std::string::npos;
    o["brdf"] = is_file ? path_from(p.brdf, folder) : p.brdf;
    if (!p.nashiji_file.empty())
      o["nashiji"] = path_from(p.nashiji_file, folder);
    else if (!p.nashiji_inline.empty())
      o["nashiji"] = Out::parse(p.nashiji_inline);
    if (p.mirror) o["mirror"] = true;
    pieces.push_back(o);
  }
  doc["pieces"] = pieces;
  doc["coat"] = {{"ior", decimal(e.coat.ior)}, {"strength", decimal(e.coat.strength)}, {"tint", colour(e.coat.tint)}};
  Out lights = Out::array();
  for (const ExhibitLight& l : e.lights) {
    Out o;
    const bool directional = l.kind == ExhibitLight::Kind::kDirectional;
    o["type"] = directional ? "directional" : "point";
    o["fixed_to"] = l.frame == ExhibitLight::Frame::kRoom ? "room" : "camera";
    if (directional)
      o["direction"] = numbers(l.direction);
    else
      o["position"] = numbers(l.position);
    o["colour"] = colour(l.colour);
    o["intensity"] = decimal(l.intensity);
    if (!directional) o["falloff"] = numbers(l.falloff);
    lights.push_back(o);
  }
  doc["lights"] = lights;
  const Camera& c = e.camera;
  doc["camera"] = {{"fov", decimal(c.fov_deg)},
                   {"target", numbers(c.target)},
                   {"home",
                    {{"yaw", decimal(c.home_yaw_deg)},
                     {"pitch", decimal(c.home_pitch_deg)},
                     {"distance", decimal(c.home_distance)}}},
                   {"yaw_limits", numbers(c.yaw_limits_deg)},
                   {"pitch_limits", numbers(c.pitch_limits_deg)},
                   {"distance_limits", numbers(c.distance_limits)}};
  doc["background"] = colour(e.background);
  doc["exposure"] = decimal(e.exposure_ev);
  doc["tone_mapping"] = kToneNames[static_cast<std::size_t>(e.tone_mapping)];
  const Attract& a = e.attract;
  doc["attract"] = {{"turntable_speed", decimal(a.turntable_speed_deg_s)},
                    {"resume_delay", decimal(a.resume_delay_s)},
                    {"spin_ramp", decimal(a.spin_ramp_s)},
                    {"idle_timeout", decimal(a.idle_timeout_s)},
                    {"return_duration", decimal(a.return_duration_s)}};
  const Kiosk& k = e.kiosk;
  doc["kiosk"] = {{"frame_size", {k.frame_size.x, k.frame_size.y}},
                  {"fullscreen", k.fullscreen},
                  {"frame_time_overlay", k.frame_time_overlay},
                  {"texture_budget_mb", k.texture_budget_mb},
                  {"quit_chord", chord_text(k.quit)}};
  const Quality& q = e.quality;
  doc["quality"] = {{"level", kQualityLevels[static_cast<std::size_t>(q.level)]},
                    {"samples", q.samples},
                    {"anisotropy", q.anisotropy},
                    {"shadows", q.shadows},
                    {"shadow_map_size", q.shadow_map_size},
                    {"shadow_lights", kShadowLights[q.shadow_every_light ? 1 : 0]},
                    {"shadow_min_share", decimal(q.shadow_min_share)},
                    {"coat_transmittance", q.coat_transmittance},
                    {"reflections", q.reflections},
                    {"target_fps", decimal(q.target_fps)},
                    {"adaptive", q.adaptive}};
  if (!e.environment.file.empty()) {
    const std::string name = e.environment.file.string();
    const bool builtin =
        std::find(kBuiltinEnvironments.begin(), kBuiltinEnvironments.end(), name) != kBuiltinEnvironments.end();
    std::string written = builtin ? name : path_from(e.environment.file, folder);
    if (!builtin &&
        std::find(kBuiltinEnvironments.begin(), kBuiltinEnvironments.end(), written) != kBuiltinEnvironments.end())
      written = "./" + written;  // a file that shares a built-in's name
    doc["environment"] = {{"file", written},
                          {"rotation", decimal(e.environment.rotation_deg)},
                          {"intensity", decimal(e.environment.intensity)}};
  }
  return inline_short_arrays(doc.dump(2)) + "\n";
}

}  // namespace urushi
