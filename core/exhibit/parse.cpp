#include "core/exhibit/parse.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/brdf/presets.h"
#include "core/exhibit/image_header.h"
#include "core/image/colour.h"
#include "core/json/json_text.h"

namespace urushi {
namespace {

using Json = nlohmann::json;

// ---- messages ---------------------------------------------------------------------------------------------

// What the file says, as nlohmann's parse errors put it, without its "[json.exception...] parse error at
// line L, column C: " prefix: the position is given in the file:line:column form instead.
std::string syntax_problem(const std::string& what) {
  const std::size_t colon = what.find(": ");
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

// ---- the reader -------------------------------------------------------------------------------------------

// Reads values out of the document, remembering the first problem. Once a problem is found every further
// read is a no-op, so the code below reads straight down the schema and checks failed() at the end.
class Reader {
 public:
  Reader(std::filesystem::path file) : file_(std::move(file)), folder_(file_.parent_path()) {}

  bool failed() const { return error_.has_value(); }
  Error error() const { return *error_; }
  const std::filesystem::path& folder() const { return folder_; }

  void fail(const std::string& path, const std::string& problem) {
    if (!error_) error_ = Error{file_.string() + ": " + (path.empty() ? "" : path + ": ") + problem};
  }

  static std::string child(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  // An object whose keys must all be in `allowed`. Returns null (and fails) when `value` is not an object.
  const Json* object(const Json& value, const std::string& path, const std::vector<std::string>& allowed) {
    if (failed()) return nullptr;
    if (!value.is_object()) {
      fail(path, "expected an object {...}, got " + json_described(value));
      return nullptr;
    }
    for (const auto& [key, unused] : value.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      const auto guess = nearest_word(key, allowed);
      fail(child(path, key), guess ? "unknown key '" + key + "' (did you mean '" + *guess + "'?)"
                                   : "unknown key '" + key + "' (allowed: " + joined(allowed) + ")");
      return nullptr;
    }
    return &value;
  }

  static const Json* member(const Json* object, const std::string& key) {
    if (!object) return nullptr;
    const auto it = object->find(key);
    return it == object->end() ? nullptr : &*it;
  }

  void number(const Json* object, const std::string& path, const std::string& key, double min, double max,
              float& out) {
    const Json* v = member(object, key);
    if (v && !failed()) number_value(*v, child(path, key), min, max, out);
  }

  void number_value(const Json& v, const std::string& path, double min, double max, float& out) {
    if (failed()) return;
    if (!v.is_number()) return fail(path, "expected a number, got " + json_described(v));
    const double d = v.get<double>();
    if (!(d >= min && d <= max))
      return fail(path, json_shown(v) + " is out of range [" + number_text(min) + ", " + number_text(max) + "]");
    out = static_cast<float>(d);
  }

  void integer(const Json* object, const std::string& path, const std::string& key, long long min,
               long long max, int& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    integer_value(*v, child(path, key), min, max, out);
  }

  void integer_value(const Json& v, const std::string& path, long long min, long long max, int& out) {
    if (failed()) return;
    if (!v.is_number_integer()) return fail(path, "expected a whole number, got " + json_described(v));
    // Unsigned values beyond long long are out of range either way.
    const bool too_big = v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(max);
    const long long n = too_big ? max : v.get<long long>();
    if (too_big || n < min || n > max)
      return fail(path, json_shown(v) + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    out = static_cast<int>(n);
  }

  void boolean(const Json* object, const std::string& path, const std::string& key, bool& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    if (!v->is_boolean()) return fail(child(path, key), "expected true or false, got " + json_described(*v));
    out = v->get<bool>();
  }

  void text(const Json* object, const std::string& path, const std::string& key, std::size_t max_bytes,
            bool one_line, std::string& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    const std::string where = child(path, key);
    if (!v->is_string()) return fail(where, "expected a string, got " + json_described(*v));
    const std::string& s = v->get_ref<const std::string&>();
    if (s.size() > max_bytes)
      return fail(where, "too long: " + std::to_string(s.size()) + " bytes, at most " + std::to_string(max_bytes));
    if (one_line && s.find_first_of("\r\n") != std::string::npos) return fail(where, "must be one line");
    out = s;
  }

  // One of `names` (a string), returning its index.
  void choice(const Json* object, const std::string& path, const std::string& key,
              const std::vector<std::string>& names, int& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    const std::string where = child(path, key);
    if (!v->is_string()) return fail(where, "expected one of " + joined(names) + ", got " + json_described(*v));
    const std::string& s = v->get_ref<const std::string&>();
    const auto it = std::find(names.begin(), names.end(), s);
    if (it != names.end()) {
      out = static_cast<int>(it - names.begin());
      return;
    }
    const auto guess = nearest_word(s, names);
    fail(where, "'" + s + "' is not one of " + joined(names) + (guess ? " (did you mean '" + *guess + "'?)" : ""));
  }

  void vec3(const Json* object, const std::string& path, const std::string& key, double min, double max,
            glm::vec3& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    numbers(*v, child(path, key), 3, min, max, &out[0]);
  }

  void vec2(const Json* object, const std::string& path, const std::string& key, double min, double max,
            glm::vec2& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    numbers(*v, child(path, key), 2, min, max, &out[0]);
  }

  void numbers(const Json& v, const std::string& path, std::size_t count, double min, double max, float* out) {
    if (!v.is_array() || v.size() != count) {
      return fail(path, "expected " + std::to_string(count) + " numbers [" + std::string(count == 2 ? "a, b" : "x, y, z") +
                            "], got " + json_described(v));
    }
    std::array<float, 3> values{};
    for (std::size_t i = 0; i < count; ++i) number_value(v[i], path + "[" + std::to_string(i) + "]", min, max, values[i]);
    if (!failed()) std::copy_n(values.begin(), count, out);
  }

  // "#rrggbb" (sRGB, the way colours are picked) or [r, g, b] (linear, each in [0, 1]).
  void colour(const Json* object, const std::string& path, const std::string& key, glm::vec3& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    const std::string where = child(path, key);
    if (v->is_string()) {
      const auto c = parse_srgb_hex(v->get_ref<const std::string&>());
      if (!c) return fail(where, "expected a colour \"#rrggbb\" (sRGB) or [r, g, b] (linear), got " + json_shown(*v));
      out = *c;
      return;
    }
    if (!v->is_array()) return fail(where, "expected a colour \"#rrggbb\" (sRGB) or [r, g, b] (linear), got " + json_described(*v));
    numbers(*v, where, 3, 0.0, 1.0, &out[0]);
  }

  // A file named relative to the exhibit's folder, which must exist.
  void file(const Json& v, const std::string& path, const std::string& what, std::filesystem::path& out) {
    if (failed()) return;
    if (!v.is_string() || v.get_ref<const std::string&>().empty())
      return fail(path, "expected " + what + " path, got " + json_described(v));
    const std::filesystem::path given = v.get<std::string>();
    const std::filesystem::path resolved = (given.is_absolute() ? given : folder_ / given).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::exists(resolved, ec))
      return fail(path, "no such file '" + given.string() + "' (looked for " + resolved.string() + ")");
    if (!std::filesystem::is_regular_file(resolved, ec))
      return fail(path, "'" + given.string() + "' is not a regular file");
    out = resolved;
  }


 private:
  std::filesystem::path file_;
  std::filesystem::path folder_;
  std::optional<Error> error_;
};

// ---- the schema -------------------------------------------------------------------------------------------

const std::vector<std::string> kTopKeys = {"format",   "title",   "caption",    "pieces",       "coat",
                                           "lights",   "camera",  "background", "exposure",     "tone_mapping",
                                           "attract",  "kiosk"};
const std::vector<std::string> kPieceKeys = {"name",  "shape",   "mesh",   "position", "rotation",
                                             "scale", "texture", "urushi", "brdf", "nashiji"};
const std::vector<std::string> kCoatKeys = {"ior", "strength", "tint"};
const std::vector<std::string> kLightKeys = {"type",      "fixed_to", "direction", "position",
                                             "colour",    "intensity", "falloff"};
const std::vector<std::string> kCameraKeys = {"fov", "target", "home", "yaw_limits", "pitch_limits", "distance_limits"};
const std::vector<std::string> kHomeKeys = {"yaw", "pitch", "distance"};
const std::vector<std::string> kAttractKeys = {"turntable_speed", "resume_delay", "spin_ramp", "idle_timeout",
                                               "return_duration"};
const std::vector<std::string> kKioskKeys = {"frame_size", "fullscreen", "frame_time_overlay", "texture_budget_mb",
                                             "quit_chord"};
const std::vector<std::string> kToneNames = {"aces", "reinhard", "none"};
const std::vector<std::string> kLightTypes = {"directional", "point"};
const std::vector<std::string> kLightFrames = {"room", "camera"};

constexpr std::size_t kMaxPieces = 64;
constexpr std::size_t kTitleBytes = 200, kCaptionBytes = 2000, kNameBytes = 100;

void read_placement(Reader& r, const Json* o, const std::string& path, Placement& p) {
  r.vec3(o, path, "position", -100.0, 100.0, p.position);
  r.vec3(o, path, "rotation", -360.0, 360.0, p.rotation_deg);
  if (const Json* s = Reader::member(o, "scale"); s && s->is_number()) {
    float uniform = 1.0f;
    r.number_value(*s, Reader::child(path, "scale"), 1e-4, 1e4, uniform);
    p.scale = glm::vec3(uniform);
  } else {
    r.vec3(o, path, "scale", 1e-4, 1e4, p.scale);
  }
}

void read_brdf(Reader& r, const Json* o, const std::string& path, std::string& out) {
  const Json* v = Reader::member(o, "brdf");
  if (!v || r.failed()) return;
  const std::string where = Reader::child(path, "brdf");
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
    return r.fail(where, "unknown BRDF preset '" + s + "'" +
                             (guess ? " (did you mean '" + *guess + "'?)" : " (presets: " + joined(presets) + ")"));
  }
  std::filesystem::path file;
  r.file(*v, where, "a BRDF", file);
  out = file.string();
}

void read_piece(Reader& r, const Json& value, const std::string& path, std::size_t index, Piece& piece) {
  const Json* o = r.object(value, path, kPieceKeys);
  if (!o) return;
  piece.name = "piece " + std::to_string(index + 1);
  r.text(o, path, "name", kNameBytes, true, piece.name);
  const Json* shape = Reader::member(o, "shape");
  const Json* mesh = Reader::member(o, "mesh");
  if (shape && mesh) return r.fail(path, "give either 'shape' or 'mesh', not both");
  if (!shape && !mesh) return r.fail(path, "missing 'shape' (a built-in shape) or 'mesh' (an OBJ file)");
  if (shape) {
    std::vector<std::string> names = exhibit_shape_names();
    int which = 0;
    r.choice(o, path, "shape", names, which);
    piece.shape = names[static_cast<std::size_t>(which)];
  } else {
    r.file(*mesh, Reader::child(path, "mesh"), "an OBJ", piece.mesh);
  }
  read_placement(r, o, path, piece.placement);
  if (const Json* t = Reader::member(o, "texture")) {
    const std::string where = Reader::child(path, "texture");
    if (t->is_string() && *t == "builtin") piece.texture = TextureKind::kBuiltin;
    else if (t->is_string() && *t == "none") piece.texture = TextureKind::kNone;
    else if (!t->is_string()) r.fail(where, "expected \"builtin\", \"none\" or a PNG/JPEG path, got " + json_described(*t));
    else {
      piece.texture = TextureKind::kFile;
      r.file(*t, where, "a texture", piece.texture_file);
    }
  }
  r.colour(o, path, "urushi", piece.urushi);
  read_brdf(r, o, path, piece.brdf);
  // The coat itself is read by core/nashiji, which the exhibit does not link: here only that it is a file
  // that exists or an object.
  if (const Json* n = Reader::member(o, "nashiji"); n && !r.failed()) {
    const std::string where = Reader::child(path, "nashiji");
    if (n->is_object()) piece.nashiji_inline = n->dump();
    else if (n->is_string()) r.file(*n, where, "a nashiji coat", piece.nashiji_file);
    else r.fail(where, "expected a nashiji coat file (docs/nashiji_file.md) or a coat object {...}, got " + json_described(*n));
  }
}

void read_light(Reader& r, const Json& value, const std::string& path, ExhibitLight& light) {
  const Json* o = r.object(value, path, kLightKeys);
  if (!o) return;
  if (!Reader::member(o, "type")) return r.fail(path, "missing 'type' (directional or point)");
  int kind = 0, frame = 0;
  r.choice(o, path, "type", kLightTypes, kind);
  r.choice(o, path, "fixed_to", kLightFrames, frame);
  light.kind = kind == 0 ? ExhibitLight::Kind::kDirectional : ExhibitLight::Kind::kPoint;
  light.frame = frame == 0 ? ExhibitLight::Frame::kRoom : ExhibitLight::Frame::kCamera;
  const bool directional = light.kind == ExhibitLight::Kind::kDirectional;
  if (directional && (Reader::member(o, "position") || Reader::member(o, "falloff")))
    return r.fail(Reader::child(path, Reader::member(o, "position") ? "position" : "falloff"),
                  "a directional light has a direction, not a position or falloff");
  if (!directional && Reader::member(o, "direction"))
    return r.fail(Reader::child(path, "direction"), "a point light has a position, not a direction");
  r.vec3(o, path, "direction", -1e3, 1e3, light.direction);
  if (!r.failed() && glm::length(light.direction) < 1e-6f)
    return r.fail(Reader::child(path, "direction"), "must not be zero");
  r.vec3(o, path, "position", -1e3, 1e3, light.position);
  r.colour(o, path, "colour", light.colour);
  r.number(o, path, "intensity", 0.0, 1000.0, light.intensity);
  if (!r.failed() && !(light.intensity > 0.0f)) return r.fail(Reader::child(path, "intensity"), "must be more than 0");
  r.vec3(o, path, "falloff", 0.0, 1e3, light.falloff);
  if (!r.failed() && !(light.falloff.x > 0.0f))
    return r.fail(Reader::child(path, "falloff"), "the constant term kc must be more than 0");
  if (!r.failed() && !directional && glm::length(light.position) < 1e-3f)
    return r.fail(Reader::child(path, "position"), "a point light cannot sit at the origin, where the piece is");
}

void read_limits(Reader& r, const Json* o, const std::string& path, const std::string& key, double min, double max,
                 glm::vec2& out) {
  r.vec2(o, path, key, min, max, out);
  if (!r.failed() && out.x > out.y)
    r.fail(Reader::child(path, key), "the first limit is above the second");
}

void within(Reader& r, const std::string& path, float value, glm::vec2 limits, const std::string& limit_key) {
  if (!r.failed() && (value < limits.x || value > limits.y))
    r.fail(path, number_text(value) + " is outside " + limit_key + " [" + number_text(limits.x) + ", " +
                     number_text(limits.y) + "]");
}

void read_camera(Reader& r, const Json& value, const std::string& path, Camera& c) {
  const Json* o = r.object(value, path, kCameraKeys);
  if (!o) return;
  r.number(o, path, "fov", 5.0, 120.0, c.fov_deg);
  r.vec3(o, path, "target", -100.0, 100.0, c.target);
  read_limits(r, o, path, "yaw_limits", -180.0, 180.0, c.yaw_limits_deg);
  read_limits(r, o, path, "pitch_limits", -89.0, 89.0, c.pitch_limits_deg);
  read_limits(r, o, path, "distance_limits", 0.01, 100.0, c.distance_limits);
  const std::string home_path = Reader::child(path, "home");
  if (const Json* h = Reader::member(o, "home"); h && (h = r.object(*h, home_path, kHomeKeys))) {
    r.number(h, home_path, "yaw", -180.0, 180.0, c.home_yaw_deg);
    r.number(h, home_path, "pitch", -89.0, 89.0, c.home_pitch_deg);
    r.number(h, home_path, "distance", 0.01, 100.0, c.home_distance);
  }
  within(r, home_path + ".yaw", c.home_yaw_deg, c.yaw_limits_deg, path + ".yaw_limits");
  within(r, home_path + ".pitch", c.home_pitch_deg, c.pitch_limits_deg, path + ".pitch_limits");
  within(r, home_path + ".distance", c.home_distance, c.distance_limits, path + ".distance_limits");
}

void read_attract(Reader& r, const Json& value, const std::string& path, Attract& a) {
  const Json* o = r.object(value, path, kAttractKeys);
  if (!o) return;
  r.number(o, path, "turntable_speed", -90.0, 90.0, a.turntable_speed_deg_s);
  r.number(o, path, "resume_delay", 0.0, 600.0, a.resume_delay_s);
  r.number(o, path, "spin_ramp", 0.0, 30.0, a.spin_ramp_s);
  r.number(o, path, "idle_timeout", 1.0, 3600.0, a.idle_timeout_s);
  r.number(o, path, "return_duration", 0.0, 30.0, a.return_duration_s);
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
void read_chord(Reader& r, const Json* o, const std::string& path, KeyChord& chord) {
  const Json* v = Reader::member(o, "quit_chord");
  if (!v || r.failed()) return;
  const std::string where = Reader::child(path, "quit_chord");
  if (!v->is_string()) return r.fail(where, "expected a key chord such as \"ctrl+alt+shift+q\", got " + json_described(*v));
  std::string text = v->get<std::string>();
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, '+');) parts.push_back(part);
  if (parts.empty() || text.back() == '+') return r.fail(where, "'" + v->get<std::string>() + "' has no key after its modifiers");
  KeyChord out{false, false, false, false, parts.back()};
  int modifiers = 0;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    bool* flag = parts[i] == "ctrl" || parts[i] == "control" ? &out.control
                 : parts[i] == "alt"                          ? &out.alt
                 : parts[i] == "shift"                        ? &out.shift
                 : parts[i] == "super"                        ? &out.super
                                                              : nullptr;
    if (!flag) return r.fail(where, "'" + parts[i] + "' is not a modifier (ctrl, alt, shift, super)");
    if (*flag) return r.fail(where, "'" + parts[i] + "' appears twice");
    *flag = true;
    ++modifiers;
  }
  if (std::find(kChordKeys.begin(), kChordKeys.end(), out.key) == kChordKeys.end())
    return r.fail(where, "'" + out.key + "' is not a key the chord can end with (a letter, a digit, escape, f1 ... f12)");
  if (modifiers < 2) return r.fail(where, "needs at least two modifiers, so that no visitor can quit by accident");
  chord = out;
}

void read_kiosk(Reader& r, const Json& value, const std::string& path, Kiosk& k) {
  const Json* o = r.object(value, path, kKioskKeys);
  if (!o) return;
  if (const Json* size = Reader::member(o, "frame_size"); size && !r.failed()) {
    const std::string where = Reader::child(path, "frame_size");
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

std::string megabytes(std::uintmax_t bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buffer;
}

// Every distinct texture, from its header, against kMaxTextureSide and the budget; the error is on the piece
// whose texture first takes the total over.
void check_textures(Reader& r, const Exhibit& e) {
  const std::uintmax_t budget = static_cast<std::uintmax_t>(e.kiosk.texture_budget_mb) << 20;
  std::map<std::filesystem::path, bool> counted;
  bool builtin_counted = false;
  std::uintmax_t total = 0;
  for (std::size_t i = 0; i < e.pieces.size() && !r.failed(); ++i) {
    const Piece& p = e.pieces[i];
    const std::string where = "pieces[" + std::to_string(i) + "].texture";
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
      what = "'" + p.texture_file.filename().string() + "'";
      if (size.x > kMaxTextureSide || size.y > kMaxTextureSide)
        return r.fail(where, what + " is " + std::to_string(size.x) + "x" + std::to_string(size.y) +
                                 ", larger than the renderer's " + std::to_string(kMaxTextureSide) + " pixels a side");
    } else {
      continue;
    }
    const std::uintmax_t bytes = texture_bytes(size.x, size.y);
    total += bytes;
    if (total > budget)
      return r.fail(where, what + " (" + std::to_string(size.x) + "x" + std::to_string(size.y) + ", " + megabytes(bytes) +
                               " with mipmaps) brings the textures to " + megabytes(total) +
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
  Json doc;
  try {
    doc = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // e.byte is 1-based, just past the offending character.
    const std::size_t at = std::min(text.size(), e.byte == 0 ? 0 : static_cast<std::size_t>(e.byte - 1));
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < at; ++i) text[i] == '\n' ? (++line, column = 1) : ++column;
    const std::string problem = syntax_problem(e.what());
    return Error{file.string() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                 (problem.rfind("syntax error", 0) == 0 ? problem : "syntax error: " + problem)};
  }

  Reader r(file);
  Exhibit e;
  e.source = file;
  const Json* top = r.object(doc, "", kTopKeys);
  if (!top) {
    if (!doc.is_object()) return Error{file.string() + ": an exhibit is a JSON object {...}, not " + json_described(doc)};
    return r.error();
  }
  const Json* format = Reader::member(top, "format");
  if (!format) return r.fail("format", std::string("missing: an exhibit starts with \"format\": \"") + kExhibitFormat + "\""), r.error();
  if (*format != kExhibitFormat)
    return r.fail("format", json_shown(*format) + " is not a format this urushi reads (\"" + kExhibitFormat + "\")"), r.error();

  r.text(top, "", "title", kTitleBytes, true, e.title);
  r.text(top, "", "caption", kCaptionBytes, false, e.caption);

  const Json* pieces = Reader::member(top, "pieces");
  if (!pieces) r.fail("pieces", "missing: an exhibit needs at least one piece");
  else if (!pieces->is_array() || pieces->empty() || pieces->size() > kMaxPieces)
    r.fail("pieces", "expected an array of 1 to " + std::to_string(kMaxPieces) + " pieces, got " + json_described(*pieces));
  else {
    e.pieces.resize(pieces->size());
    for (std::size_t i = 0; i < pieces->size(); ++i)
      read_piece(r, (*pieces)[i], "pieces[" + std::to_string(i) + "]", i, e.pieces[i]);
  }

  if (const Json* coat = Reader::member(top, "coat"); coat && (coat = r.object(*coat, "coat", kCoatKeys))) {
    r.number(coat, "coat", "ior", 1.0, 3.0, e.coat.ior);
    r.number(coat, "coat", "strength", 0.0, 1.0, e.coat.strength);
    r.colour(coat, "coat", "tint", e.coat.tint);
  }

  if (const Json* lights = Reader::member(top, "lights")) {
    if (!lights->is_array() || lights->empty() || lights->size() > static_cast<std::size_t>(kMaxLights))
      r.fail("lights", "expected an array of 1 to " + std::to_string(kMaxLights) + " lights, got " + json_described(*lights));
    else {
      e.lights.resize(lights->size());
      for (std::size_t i = 0; i < lights->size(); ++i)
        read_light(r, (*lights)[i], "lights[" + std::to_string(i) + "]", e.lights[i]);
    }
  } else {
    e.lights = default_lights();
  }

  if (const Json* camera = Reader::member(top, "camera")) read_camera(r, *camera, "camera", e.camera);
  else read_camera(r, Json::object(), "camera", e.camera);  // the defaults still meet the limits' checks
  r.colour(top, "", "background", e.background);
  r.number(top, "", "exposure", -10.0, 10.0, e.exposure_ev);
  int tone = 0;
  r.choice(top, "", "tone_mapping", kToneNames, tone);
  e.tone_mapping = static_cast<ToneMapping>(tone);
  if (const Json* attract = Reader::member(top, "attract")) read_attract(r, *attract, "attract", e.attract);
  if (!r.failed() && !(e.attract.idle_timeout_s > e.attract.resume_delay_s))
    r.fail("attract.idle_timeout", "must be longer than attract.resume_delay (" + number_text(e.attract.resume_delay_s) + " s)");
  if (const Json* kiosk = Reader::member(top, "kiosk")) read_kiosk(r, *kiosk, "kiosk", e.kiosk);

  if (!r.failed()) check_textures(r, e);
  if (r.failed()) return r.error();
  return e;
}

Result<Exhibit> read_exhibit(const std::filesystem::path& file) {
  const std::string where = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return error_at(where, "no such file");
  if (!std::filesystem::is_regular_file(file, ec)) return error_at(where, "not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return error_at(where, "cannot read its size");
  if (size > kMaxExhibitFileBytes)
    return error_at(where, "too large for an exhibit file (" + std::to_string(size) + " bytes, at most " +
                               std::to_string(kMaxExhibitFileBytes) + ")");
  std::ifstream in(file, std::ios::binary);
  if (!in) return error_at(where, "cannot open");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) return error_at(where, "read failed");
  return parse_exhibit(text, file);
}

// ---- writing ----------------------------------------------------------------------------------------------

namespace {

// A float as the shortest decimal that reads back to it, so 0.6f is written 0.6 and not 0.60000002384.
Json decimal(float v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  (void)ec;
  *end = '\0';
  const double d = std::strtod(buffer, nullptr);
  if (d == std::floor(d) && std::abs(d) < 1e9) return static_cast<long long>(d);
  return d;
}

Json numbers(const float* v, int n) {
  Json a = Json::array();
  for (int i = 0; i < n; ++i) a.push_back(decimal(v[i]));
  return a;
}
Json numbers(const glm::vec3& v) { return numbers(&v[0], 3); }
Json numbers(const glm::vec2& v) { return numbers(&v[0], 2); }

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
    if (!p.shape.empty()) o["shape"] = p.shape;
    else o["mesh"] = path_from(p.mesh, folder);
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
    if (!p.nashiji_file.empty()) o["nashiji"] = path_from(p.nashiji_file, folder);
    else if (!p.nashiji_inline.empty()) o["nashiji"] = Out::parse(p.nashiji_inline);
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
    if (directional) o["direction"] = numbers(l.direction);
    else o["position"] = numbers(l.position);
    o["colour"] = colour(l.colour);
    o["intensity"] = decimal(l.intensity);
    if (!directional) o["falloff"] = numbers(l.falloff);
    lights.push_back(o);
  }
  doc["lights"] = lights;
  const Camera& c = e.camera;
  doc["camera"] = {{"fov", decimal(c.fov_deg)},
                   {"target", numbers(c.target)},
                   {"home", {{"yaw", decimal(c.home_yaw_deg)}, {"pitch", decimal(c.home_pitch_deg)},
                             {"distance", decimal(c.home_distance)}}},
                   {"yaw_limits", numbers(c.yaw_limits_deg)},
                   {"pitch_limits", numbers(c.pitch_limits_deg)},
                   {"distance_limits", numbers(c.distance_limits)}};
  doc["background"] = colour(e.background);
  doc["exposure"] = decimal(e.exposure_ev);
  doc["tone_mapping"] = kToneNames[static_cast<std::size_t>(e.tone_mapping)];
  const Attract& a = e.attract;
  doc["attract"] = {{"turntable_speed", decimal(a.turntable_speed_deg_s)}, {"resume_delay", decimal(a.resume_delay_s)},
                    {"spin_ramp", decimal(a.spin_ramp_s)},               {"idle_timeout", decimal(a.idle_timeout_s)},
                    {"return_duration", decimal(a.return_duration_s)}};
  const Kiosk& k = e.kiosk;
  doc["kiosk"] = {{"frame_size", {k.frame_size.x, k.frame_size.y}}, {"fullscreen", k.fullscreen},
                  {"frame_time_overlay", k.frame_time_overlay},     {"texture_budget_mb", k.texture_budget_mb},
                  {"quit_chord", chord_text(k.quit)}};
  return inline_short_arrays(doc.dump(2)) + "\n";
}

}  // namespace urushi
