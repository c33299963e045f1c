#include "core/nashiji/coat_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <span>
#include <system_error>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/base/atomic_file.h"
#include "core/brdf/presets.h"
#include "core/image/colour.h"
#include "core/image/image_io.h"
#include "core/image/png.h"
#include "core/json/json_text.h"
#include "core/nashiji/builtin_nashiji.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The allowed word a typo most likely meant, as exhibit files suggest it.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& allowed) {
  const auto best = nearest_word(word, allowed);
  return best ? " (did you mean '" + *best + "'?)" : " (allowed: " + joined(allowed) + ")";
}

// coat.h's ranges, stated once per key so that the check and its message cannot disagree.
struct Range {
  double min, max;
  bool open_min = false, open_max = false;

  bool holds(double v) const {
    return std::isfinite(v) && (open_min ? v > min : v >= min) && (open_max ? v < max : v <= max);
  }
  std::string text() const {
    if (max == kInf) return std::string(open_min ? "> " : ">= ") + number_text(min);
    return std::string("in ") + (open_min ? "(" : "[") + number_text(min) + ", " + number_text(max) +
           (open_max ? ")" : "]");
  }
};

constexpr Range kPositive{0, kInf, true};
constexpr Range kNonNegative{0, kInf};
constexpr Range kFraction{0, 1};
constexpr Range kRatio{0, 1, true};          // (0, 1]
constexpr Range kIndex{1, 3};                 // cured urushi ≈ 1.5
constexpr Range kPanelSide{0, 10, true};      // metres: a lid, a tray, a screen panel
constexpr Range kPatchSide{0, 1, true};       // metres
constexpr Range kSigmaLn{0, 2};
constexpr Range kTiltDeg{0, 90};

// Reads values out of the document, remembering the first problem; once one is found every further read is a
// no-op, so the schema below reads straight down and checks failed() at the end (as core/exhibit's reader).
class Reader {
 public:
  explicit Reader(fs::path file) : file_(std::move(file)), folder_(file_.parent_path()) {}

  bool failed() const { return error_.has_value(); }
  Error error() const { return *error_; }

  void fail(const std::string& path, const std::string& problem) {
    if (!error_) error_ = Error{file_.string() + ": " + (path.empty() ? "" : path + ": ") + problem};
  }

  static std::string child(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  static const Json* member(const Json* object, const std::string& key) {
    if (!object) return nullptr;
    const auto it = object->find(key);
    return it == object->end() ? nullptr : &*it;
  }

  // An object whose keys must all be in `allowed`; null (and failed) otherwise.
  const Json* object(const Json& value, const std::string& path, const std::vector<std::string>& allowed) {
    if (failed()) return nullptr;
    if (!value.is_object()) {
      fail(path, "expected an object {...}, got " + json_described(value));
      return nullptr;
    }
    for (const auto& [key, unused] : value.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      fail(child(path, key), "unknown key '" + key + "'" + did_you_mean(key, allowed));
      return nullptr;
    }
    return &value;
  }

  // The member `key` of `object` as an object of `allowed` keys; null when absent or failed.
  const Json* sub_object(const Json* object, const std::string& path, const std::string& key,
                         const std::vector<std::string>& allowed) {
    const Json* v = member(object, key);
    return v ? this->object(*v, child(path, key), allowed) : nullptr;
  }

  template <class T>
  void number_value(const Json& v, const std::string& path, Range range, T& out, double scale = 1.0) {
    if (failed()) return;
    if (!v.is_number()) return fail(path, "expected a number, got " + json_described(v));
    const double d = v.get<double>();
    if (!range.holds(d)) return fail(path, "must be " + range.text() + ", got " + json_shown(v));
    out = static_cast<T>(d * scale);
  }

  template <class T>
  void number(const Json* object, const std::string& path, const std::string& key, Range range, T& out,
              double scale = 1.0) {
    if (const Json* v = member(object, key)) number_value(*v, child(path, key), range, out, scale);
  }

  template <class Vec>
  void numbers(const Json* object, const std::string& path, const std::string& key, Range range, Vec& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    const std::string where = child(path, key);
    const int n = Vec::length();
    if (!v->is_array() || v->size() != static_cast<std::size_t>(n))
      return fail(where, "expected " + std::to_string(n) + " numbers " + (n == 2 ? "[w, h]" : "[r, g, b]") +
                             ", got " + json_described(*v));
    Vec values = out;
    for (int i = 0; i < n; ++i)
      number_value((*v)[static_cast<std::size_t>(i)], where + "[" + std::to_string(i) + "]", range, values[i]);
    if (!failed()) out = values;
  }

  // "#rrggbb" (sRGB, as a colour picker gives it) or [r, g, b] (linear, each in [0, 1]), as exhibits allow.
  void colour(const Json* object, const std::string& path, const std::string& key, glm::vec3& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    const std::string where = child(path, key);
    if (!v->is_string()) {
      if (!v->is_array())
        return fail(where, "expected a colour \"#rrggbb\" (sRGB) or [r, g, b] (linear), got " + json_described(*v));
      return numbers(object, path, key, kFraction, out);
    }
    const auto c = parse_srgb_hex(v->get_ref<const std::string&>());
    if (!c) return fail(where, "expected a colour \"#rrggbb\" (sRGB) or [r, g, b] (linear), got " + json_shown(*v));
    out = *c;
  }

  // One of `names`, returning its index.
  void choice(const Json* object, const std::string& path, const std::string& key,
              const std::vector<std::string>& names, int& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    const std::string where = child(path, key);
    if (!v->is_string()) return fail(where, "expected one of " + joined(names) + ", got " + json_described(*v));
    const std::string& s = v->get_ref<const std::string&>();
    const auto it = std::find(names.begin(), names.end(), s);
    if (it == names.end()) {
      const std::string hint = did_you_mean(s, names);
      return fail(where, "'" + s + "' is not one of " + joined(names) + (hint.starts_with(" (did") ? hint : ""));
    }
    out = static_cast<int>(it - names.begin());
  }

  // A file named relative to the description's folder, which must exist (whether it decodes is checked later,
  // by whoever reads it).
  void file(const Json* object, const std::string& path, const std::string& key, const std::string& what,
            fs::path& out) {
    const Json* v = member(object, key);
    if (!v || failed()) return;
    const std::string where = child(path, key);
    if (!v->is_string() || v->get_ref<const std::string&>().empty())
      return fail(where, "expected " + what + " path, got " + json_described(*v));
    const fs::path given = v->get<std::string>();
    const fs::path resolved = (given.is_absolute() ? given : folder_ / given).lexically_normal();
    std::error_code ec;
    if (!fs::exists(resolved, ec))
      return fail(where, "no such file '" + given.string() + "' (looked for " + resolved.string() + ")");
    if (!fs::is_regular_file(resolved, ec)) return fail(where, "'" + given.string() + "' is not a regular file");
    out = resolved;
  }

 private:
  fs::path file_, folder_;
  std::optional<Error> error_;
};

// ---- the schema (docs/nashiji_file.md) --------------------------------------------------------------------

const std::vector<std::string> kTopKeys = {"format", "panel", "varnish", "ground", "layers"};
const std::vector<std::string> kPanelKeys = {"size", "motif", "motif_brdf", "seed", "patch_side"};
const std::vector<std::string> kVarnishKeys = {"thickness", "absorption", "ior"};
const std::vector<std::string> kLayerKeys = {"thickness", "density", "density_map", "depth", "size",  "tilt",
                                             "alloy",     "shape",   "absorption",  "ior"};
const std::vector<std::string> kMapKeys = {"image", "extent"};
const std::vector<std::string> kDepthKeys = {"model", "mean", "spread"};
const std::vector<std::string> kSizeKeys = {"median_half_width", "sigma_ln", "aspect", "thickness_ratio"};
const std::vector<std::string> kTiltKeys = {"sigma"};
const std::vector<std::string> kAlloyKeys = {"gold", "silver", "electrum"};
const std::vector<std::string> kShapeKeys = {"e1", "e2"};
const std::vector<std::string> kDepthModels = {"uniform", "truncated_normal"};

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

void read_layer(Reader& r, const Json& value, const std::string& path, glm::dvec2 panel_size,
                NashijiLayer& layer) {
  const Json* o = r.object(value, path, kLayerKeys);
  if (!o) return;
  r.number(o, path, "thickness", kPositive, layer.thickness_m);
  r.number(o, path, "density", kNonNegative, layer.density_per_m2);
  const std::string map_path = Reader::child(path, "density_map");
  if (const Json* m = r.sub_object(o, path, "density_map", kMapKeys)) {
    if (!Reader::member(m, "image")) return r.fail(map_path, "missing 'image' (a grey PNG, JPEG or OpenEXR file)");
    fs::path image;
    r.file(m, map_path, "image", "a density map", image);
    // By default the map spans the panel: the picture is painted over the whole piece.
    DensityMapSource source{image, panel_size};
    r.numbers(m, map_path, "extent", kPositive, source.extent_m);
    layer.density_map = source;
  }
  const std::string depth_path = Reader::child(path, "depth");
  if (const Json* d = r.sub_object(o, path, "depth", kDepthKeys)) {
    int model = 0;
    r.choice(d, depth_path, "model", kDepthModels, model);
    layer.depth.model = model == 0 ? DepthModel::kUniform : DepthModel::kTruncatedNormal;
    // A mean or spread given to the uniform model would be ignored: most likely the model was forgotten.
    for (const char* key : {"mean", "spread"})
      if (layer.depth.model == DepthModel::kUniform && Reader::member(d, key))
        return r.fail(Reader::child(depth_path, key),
                      "only the truncated_normal model has one (model is uniform)");
    r.number(d, depth_path, "mean", kFraction, layer.depth.mean);
    r.number(d, depth_path, "spread", kPositive, layer.depth.spread);
  }
  const std::string size_path = Reader::child(path, "size");
  if (const Json* s = r.sub_object(o, path, "size", kSizeKeys)) {
    r.number(s, size_path, "median_half_width", kPositive, layer.size.median_half_width_m);
    r.number(s, size_path, "sigma_ln", kSigmaLn, layer.size.sigma_ln);
    r.number(s, size_path, "aspect", kRatio, layer.size.aspect);
    r.number(s, size_path, "thickness_ratio", kRatio, layer.size.thickness_ratio);
  }
  if (const Json* t = r.sub_object(o, path, "tilt", kTiltKeys))
    r.number(t, Reader::child(path, "tilt"), "sigma", kTiltDeg, layer.tilt.sigma_rad, kRadiansPerDegree);
  const std::string alloy_path = Reader::child(path, "alloy");
  if (const Json* a = r.sub_object(o, path, "alloy", kAlloyKeys)) {
    // A mix is given whole: {"silver": 1} means all silver, not silver and the default gold half and half.
    layer.alloy = {0.0, 0.0, 0.0};
    r.number(a, alloy_path, "gold", kNonNegative, layer.alloy.gold);
    r.number(a, alloy_path, "silver", kNonNegative, layer.alloy.silver);
    r.number(a, alloy_path, "electrum", kNonNegative, layer.alloy.electrum);
  }
  if (const Json* s = r.sub_object(o, path, "shape", kShapeKeys)) {
    r.number(s, Reader::child(path, "shape"), "e1", kPositive, layer.shape.e1);
    r.number(s, Reader::child(path, "shape"), "e2", kPositive, layer.shape.e2);
  }
  r.numbers(o, path, "absorption", kNonNegative, layer.absorption_per_m);
  r.number(o, path, "ior", kIndex, layer.index_of_refraction);
}

// validate() names settings by the coat's members ("nashiji layers[1].thickness_m"); the user wrote the file's
// keys, so its errors are renamed to them.
std::string file_key(const std::string& setting) {
  if (setting == "nashiji") return "layers";  // the flake budget: density × area, over all layers
  std::string key = setting.rfind("nashiji ", 0) == 0 ? setting.substr(8) : setting;
  static const std::pair<std::string, std::string> kWhole[] = {
      {"area", "panel.size"}, {"patch_side_m", "panel.patch_side"}, {"ground_colour", "ground"}};
  for (const auto& [from, to] : kWhole)
    if (key == from) return to;
  static const std::pair<std::string, std::string> kSuffixes[] = {
      {".density_map.extent_m", ".density_map.extent"},
      {".density_map", ".density_map.image"},
      {".thickness_m", ".thickness"},
      {".density_per_m2", ".density"},
      {".size.median_half_width_m", ".size.median_half_width"},
      {".tilt.sigma_rad", ".tilt.sigma"},
      {".absorption_per_m", ".absorption"},
      {".index_of_refraction", ".ior"}};
  for (const auto& [from, to] : kSuffixes)
    if (key.ends_with(from)) return key.substr(0, key.size() - from.size()) + to;
  return key;
}

Error in_file_terms(const fs::path& file, const Error& e) {
  const std::size_t colon = e.message.find(": ");
  if (colon == std::string::npos) return Error{file.string() + ": " + e.message};
  return Error{file.string() + ": " + file_key(e.message.substr(0, colon)) + e.message.substr(colon)};
}

// ---- writing ----------------------------------------------------------------------------------------------

using Out = nlohmann::ordered_json;

// A float as the shortest decimal that reads back to it, so 0.6f is written 0.6 and not 0.60000002384.
Out decimal(float v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer - 1, v);
  (void)ec;
  *end = '\0';
  return std::strtod(buffer, nullptr);
}

Out triple(glm::vec3 v) { return Out::array({decimal(v.x), decimal(v.y), decimal(v.z)}); }

Out colour(glm::vec3 c) {
  if (auto hex = exact_srgb_hex(c)) return *hex;
  return triple(c);
}

// 16 bits, so that an anti-aliased edge or a gentle gradient of density survives the file.
Status write_picture(const fs::path& path, const ImageRgbaF& image) {
  ImageRgba16 out(image.width(), image.height());
  auto q = [](float v) { return static_cast<std::uint16_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 65535.0f)); };
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const RgbaF p = image.at(x, y);
      if (std::max({p.r, p.g, p.b, p.a}) > 1.0f)
        return error_at(path.string(), "the picture has values above 1, which a PNG cannot hold");
      out.at(x, y) = Rgba16{q(p.r), q(p.g), q(p.b), q(p.a)};
    }
  return write_png16(path, out);
}

std::string written_path(const fs::path& path, const fs::path& folder) {
  const fs::path rel = path.lexically_relative(folder.empty() ? fs::path(".") : folder);
  return (rel.empty() ? path : rel).generic_string();
}

}  // namespace

Result<NashijiDescription> parse_nashiji(std::string_view text, const fs::path& file, std::size_t flake_budget) {
  Json doc;
  try {
    doc = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // e.byte is 1-based, just past the offending character; the position goes in file:line:column form.
    const std::size_t at = std::min(text.size(), e.byte == 0 ? 0 : static_cast<std::size_t>(e.byte - 1));
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < at; ++i) text[i] == '\n' ? (++line, column = 1) : ++column;
    std::string problem = e.what();
    if (const std::size_t colon = problem.find(": "); colon != std::string::npos) problem = problem.substr(colon + 2);
    return Error{file.string() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                 (problem.rfind("syntax error", 0) == 0 ? problem : "syntax error: " + problem)};
  }

  Reader r(file);
  NashijiDescription d;
  if (!doc.is_object()) return error_at(file.string(), "a nashiji description is a JSON object {...}, not " + json_described(doc));
  const Json* top = r.object(doc, "", kTopKeys);
  if (!top) return r.error();
  const Json* format = Reader::member(top, "format");
  if (!format)
    return error_at(file.string(), std::string("format: missing: a nashiji description starts with \"format\": \"") +
                                       kNashijiFormat + "\"");
  if (*format != kNashijiFormat)
    return error_at(file.string(), "format: " + json_shown(*format) + " is not a format this urushi reads (\"" +
                                       kNashijiFormat + "\")");

  if (const Json* panel = r.sub_object(top, "", "panel", kPanelKeys)) {
    r.numbers(panel, "panel", "size", kPanelSide, d.size_m);
    r.file(panel, "panel", "motif", "a motif PNG", d.motif_file);
    if (!d.motif_file.empty() && !r.failed()) {
      Result<ImageRgbaF> motif = read_image_float(d.motif_file);
      if (!motif) r.fail("panel.motif", motif.error().message);
      else d.motif = std::make_shared<const ImageRgbaF>(std::move(motif).value());
    }
    if (Reader::member(panel, "motif_brdf") && !Reader::member(panel, "motif"))
      r.fail("panel.motif_brdf", "there is no motif to draw with it (give panel.motif)");
    const std::vector<std::string> presets = preset_names();
    int preset = static_cast<int>(std::find(presets.begin(), presets.end(), d.motif_brdf) - presets.begin());
    r.choice(panel, "panel", "motif_brdf", presets, preset);
    if (!r.failed()) d.motif_brdf = presets.at(static_cast<std::size_t>(preset));
    if (const Json* seed = Reader::member(panel, "seed"); seed && !r.failed()) {
      if (!seed->is_number_unsigned()) r.fail("panel.seed", "expected a whole number >= 0, got " + json_described(*seed));
      else d.coat.seed = seed->get<std::uint64_t>();
    }
    r.number(panel, "panel", "patch_side", kPatchSide, d.coat.patch_side_m);
  }
  if (const Json* varnish = r.sub_object(top, "", "varnish", kVarnishKeys)) {
    r.number(varnish, "varnish", "thickness", kNonNegative, d.coat.varnish.thickness_m);
    r.numbers(varnish, "varnish", "absorption", kNonNegative, d.coat.varnish.absorption_per_m);
    r.number(varnish, "varnish", "ior", kIndex, d.coat.varnish.index_of_refraction);
  }
  r.colour(top, "", "ground", d.coat.ground_colour);
  if (const Json* layers = Reader::member(top, "layers"); layers && !r.failed()) {
    if (!layers->is_array() || layers->empty() || layers->size() > kMaxNashijiLayers)
      r.fail("layers", "expected an array of 1 to " + std::to_string(kMaxNashijiLayers) + " layers, got " +
                           json_described(*layers));
    else {
      // Given layers start from NashijiLayer{}, not from the default coat's layer of the same index: a layer
      // reads the same wherever it stands in the list.
      d.coat.layers.assign(layers->size(), NashijiLayer{});
      for (std::size_t i = 0; i < layers->size(); ++i)
        read_layer(r, (*layers)[i], "layers[" + std::to_string(i) + "]", d.size_m, d.coat.layers[i]);
    }
  }
  if (r.failed()) return r.error();
  if (Status s = validate(d.coat, d.size_m.x * d.size_m.y, flake_budget); !s) return in_file_terms(file, s.error());
  return d;
}

Result<NashijiDescription> read_nashiji(const fs::path& file, std::size_t flake_budget) {
  const std::string where = file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) return error_at(where, "no such file");
  if (!fs::is_regular_file(file, ec)) return error_at(where, "not a regular file");
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) return error_at(where, "cannot read its size");
  if (size > kMaxNashijiFileBytes)
    return error_at(where, "too large for a nashiji description (" + std::to_string(size) + " bytes, at most " +
                               std::to_string(kMaxNashijiFileBytes) + ")");
  std::ifstream in(file, std::ios::binary);
  if (!in) return error_at(where, "cannot open");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) return error_at(where, "read failed");
  return parse_nashiji(text, file, flake_budget);
}

Status write_nashiji(const NashijiDescription& d, const fs::path& file) {
  const fs::path folder = file.parent_path();
  const std::string stem = file.stem().string();
  Out doc;
  doc["format"] = kNashijiFormat;
  Out panel;
  panel["size"] = Out::array({d.size_m.x, d.size_m.y});
  if (d.motif || !d.motif_file.empty()) {
    fs::path motif = d.motif_file;
    if (motif.empty()) {
      motif = folder / (stem + "-motif.png");
      if (Status s = write_picture(motif, *d.motif); !s) return s;
    }
    panel["motif"] = written_path(motif, folder);
    panel["motif_brdf"] = d.motif_brdf;
  }
  panel["seed"] = d.coat.seed;
  panel["patch_side"] = d.coat.patch_side_m;
  doc["panel"] = panel;
  const TopVarnish& v = d.coat.varnish;
  doc["varnish"] = {{"thickness", v.thickness_m}, {"absorption", triple(v.absorption_per_m)},
                    {"ior", v.index_of_refraction}};
  doc["ground"] = colour(d.coat.ground_colour);
  Out layers = Out::array();
  std::map<const ImageRgbaF*, fs::path> written;  // layers sharing a picture share its file
  for (const NashijiLayer& layer : d.coat.layers) {
    Out o;
    o["thickness"] = layer.thickness_m;
    o["density"] = layer.density_per_m2;
    if (layer.density_map) {
      fs::path image;
      if (const auto* path = std::get_if<fs::path>(&layer.density_map->image)) {
        image = *path;
      } else {
        const ImageRgbaF* picture = std::get<std::shared_ptr<const ImageRgbaF>>(layer.density_map->image).get();
        if (!picture) return error_at(file.string(), "a layer's density map is an empty picture");
        auto [it, added] = written.try_emplace(picture, folder / (stem + "-density-" + std::to_string(written.size()) + ".png"));
        if (added)
          if (Status s = write_picture(it->second, *picture); !s) return s;
        image = it->second;
      }
      o["density_map"] = {{"image", written_path(image, folder)},
                          {"extent", Out::array({layer.density_map->extent_m.x, layer.density_map->extent_m.y})}};
    }
    if (layer.depth.model == DepthModel::kUniform)
      o["depth"] = {{"model", "uniform"}};
    else
      o["depth"] = {{"model", "truncated_normal"}, {"mean", layer.depth.mean}, {"spread", layer.depth.spread}};
    o["size"] = {{"median_half_width", layer.size.median_half_width_m},
                 {"sigma_ln", layer.size.sigma_ln},
                 {"aspect", layer.size.aspect},
                 {"thickness_ratio", layer.size.thickness_ratio}};
    o["tilt"] = {{"sigma", layer.tilt.sigma_rad / kRadiansPerDegree}};
    o["alloy"] = {{"gold", layer.alloy.gold}, {"silver", layer.alloy.silver}, {"electrum", layer.alloy.electrum}};
    o["shape"] = {{"e1", decimal(layer.shape.e1)}, {"e2", decimal(layer.shape.e2)}};
    o["absorption"] = triple(layer.absorption_per_m);
    o["ior"] = layer.index_of_refraction;
    layers.push_back(o);
  }
  doc["layers"] = layers;
  const std::string text = inline_short_arrays(doc.dump(2)) + "\n";
  return write_file_atomically(file, std::as_bytes(std::span(text.data(), text.size())));
}

NashijiDescription builtin_nashiji_description() {
  const NashijiPanel panel = builtin_nashiji_scene().panel;
  NashijiDescription d;
  d.size_m = panel.size_m;
  d.coat = panel.coat;
  d.motif = panel.motif;
  d.motif_brdf = "gold-metallic-paint";  // the preset builtin_nashiji_scene() draws its moon with
  return d;
}

Result<NashijiPanel> nashiji_panel(const NashijiDescription& d) {
  NashijiPanel panel;
  panel.size_m = d.size_m;
  panel.coat = d.coat;
  panel.motif = d.motif;
  if (d.motif) {
    Result<BrdfPtr> metal = make_preset(d.motif_brdf);
    if (!metal) return metal.error();
    panel.motif_metal = *metal;
  }
  const glm::vec2 size(d.size_m);
  panel.placement = glm::translate(glm::mat4(1.0f), glm::vec3(-0.5f * size.x, 0.0f, 0.5f * size.y)) *
                    glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1, 0, 0));
  return panel;
}

}  // namespace urushi
