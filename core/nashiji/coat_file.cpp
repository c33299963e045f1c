#include "core/nashiji/coat_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <span>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/read_file.h"
#include "core/brdf/presets.h"
#include "core/image/colour.h"
#include "core/image/image_io.h"
#include "core/image/png.h"
#include "core/json/json_reader.h"
#include "core/nashiji/builtin_nashiji.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();

// coat.h's ranges, stated once per key so that the check and its message cannot disagree.
constexpr Range kPositive{0, kInf, true};
constexpr Range kNonNegative{0, kInf};
constexpr Range kFraction{0, 1};
constexpr Range kRatio{0, 1, true};       // (0, 1]
constexpr Range kIndex{1, 3};             // cured urushi ≈ 1.5
constexpr Range kPanelSide{0, 10, true};  // metres: a lid, a tray, a screen panel
constexpr Range kPatchSide{0, 1, true};   // metres
constexpr Range kSigmaLn{0, 2};
constexpr Range kTiltDeg{0, 90};

// Coat files name the members of a pair and of a triple so in every message.
const std::string kWh = "[w, h]", kRgb = "[r, g, b]";

// ---- the schema (docs/nashiji_file.md) --------------------------------------------------------------------

const std::vector<std::string> kTopKeys = {"format", "panel", "varnish", "ground", "layers"};
const std::vector<std::string> kPanelKeys = {"size", "motif", "motif_brdf", "seed", "patch_side"};
const std::vector<std::string> kVarnishKeys = {"thickness", "absorption", "ior"};
const std::vector<std::string> kLayerKeys = {"thickness", "density", "density_map", "depth",      "size",
                                             "tilt",      "alloy",   "shape",       "absorption", "ior"};
const std::vector<std::string> kMapKeys = {"image", "extent"};
const std::vector<std::string> kDepthKeys = {"model", "mean", "spread"};
const std::vector<std::string> kSizeKeys = {"median_half_width", "sigma_ln", "aspect", "thickness_ratio"};
const std::vector<std::string> kTiltKeys = {"sigma"};
const std::vector<std::string> kAlloyKeys = {"gold", "silver", "electrum"};
const std::vector<std::string> kShapeKeys = {"e1", "e2"};
const std::vector<std::string> kDepthModels = {"uniform", "truncated_normal"};

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

void read_layer(JsonReader& r, const Json& value, const std::string& path, glm::dvec2 panel_size, NashijiLayer& layer) {
  const Json* o = r.object(value, path, kLayerKeys);
  if (!o) return;
  r.number(o, path, "thickness", kPositive, layer.thickness_m);
  r.number(o, path, "density", kNonNegative, layer.density_per_m2);
  const std::string map_path = JsonReader::child(path, "density_map");
  if (const Json* m = r.sub_object(o, path, "density_map", kMapKeys)) {
    if (!JsonReader::member(m, "image")) return r.fail(map_path, "missing 'image' (a grey PNG, JPEG or OpenEXR file)");
    fs::path image;
    r.file(m, map_path, "image", "a density map", image);
    // By default the map spans the panel: the picture is painted over the whole piece.
    DensityMapSource source{image, panel_size};
    r.numbers(m, map_path, "extent", kPositive, source.extent_m, kWh);
    layer.density_map = source;
  }
  const std::string depth_path = JsonReader::child(path, "depth");
  if (const Json* d = r.sub_object(o, path, "depth", kDepthKeys)) {
    int model = 0;
    r.choice(d, depth_path, "model", kDepthModels, model);
    layer.depth.model = model == 0 ? DepthModel::kUniform : DepthModel::kTruncatedNormal;
    // A mean or spread given to the uniform model would be ignored: most likely the model was forgotten.
    for (const char* key : {"mean", "spread"})
      if (layer.depth.model == DepthModel::kUniform && JsonReader::member(d, key))
        return r.fail(JsonReader::child(depth_path, key), "only the truncated_normal model has one (model is uniform)");
    r.number(d, depth_path, "mean", kFraction, layer.depth.mean);
    r.number(d, depth_path, "spread", kPositive, layer.depth.spread);
  }
  const std::string size_path = JsonReader::child(path, "size");
  if (const Json* s = r.sub_object(o, path, "size", kSizeKeys)) {
    r.number(s, size_path, "median_half_width", kPositive, layer.size.median_half_width_m);
    r.number(s, size_path, "sigma_ln", kSigmaLn, layer.size.sigma_ln);
    r.number(s, size_path, "aspect", kRatio, layer.size.aspect);
    r.number(s, size_path, "thickness_ratio", kRatio, layer.size.thickness_ratio);
  }
  if (const Json* t = r.sub_object(o, path, "tilt", kTiltKeys))
    r.number(t, JsonReader::child(path, "tilt"), "sigma", kTiltDeg, layer.tilt.sigma_rad, kRadiansPerDegree);
  const std::string alloy_path = JsonReader::child(path, "alloy");
  if (const Json* a = r.sub_object(o, path, "alloy", kAlloyKeys)) {
    // A mix is given whole: {"silver": 1} means all silver, not silver and the default gold half and half.
    layer.alloy = {0.0, 0.0, 0.0};
    r.number(a, alloy_path, "gold", kNonNegative, layer.alloy.gold);
    r.number(a, alloy_path, "silver", kNonNegative, layer.alloy.silver);
    r.number(a, alloy_path, "electrum", kNonNegative, layer.alloy.electrum);
  }
  if (const Json* s = r.sub_object(o, path, "shape", kShapeKeys)) {
    r.number(s, JsonReader::child(path, "shape"), "e1", kPositive, layer.shape.e1);
    r.number(s, JsonReader::child(path, "shape"), "e2", kPositive, layer.shape.e2);
  }
  r.numbers(o, path, "absorption", kNonNegative, layer.absorption_per_m, kRgb);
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

Out decimal(float v) {
  return shortest_decimal(v);
}

Out triple(glm::vec3 v) {
  return Out::array({decimal(v.x), decimal(v.y), decimal(v.z)});
}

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
  Result<Json> doc = parse_json(text, file);
  if (!doc) return doc.error();

  JsonReader r(file, RangeWording::kMustBe);
  NashijiDescription d;
  const Json* top = r.document(*doc, "a nashiji description", kNashijiFormat, kTopKeys);
  if (!top) return r.error();

  if (const Json* panel = r.sub_object(top, "", "panel", kPanelKeys)) {
    r.numbers(panel, "panel", "size", kPanelSide, d.size_m, kWh);
    r.file(panel, "panel", "motif", "a motif PNG", d.motif_file);
    if (!d.motif_file.empty() && !r.failed()) {
      Result<ImageRgbaF> motif = read_image_float(d.motif_file);
      if (!motif)
        r.fail("panel.motif", motif.error().message);
      else
        d.motif = std::make_shared<const ImageRgbaF>(std::move(motif).value());
    }
    if (JsonReader::member(panel, "motif_brdf") && !JsonReader::member(panel, "motif"))
      r.fail("panel.motif_brdf", "there is no motif to draw with it (give panel.motif)");
    const std::vector<std::string> presets = preset_names();
    int preset = static_cast<int>(std::find(presets.begin(), presets.end(), d.motif_brdf) - presets.begin());
    r.choice(panel, "panel", "motif_brdf", presets, preset);
    if (!r.failed()) d.motif_brdf = presets.at(static_cast<std::size_t>(preset));
    if (const Json* seed = JsonReader::member(panel, "seed"); seed && !r.failed()) {
      if (!seed->is_number_unsigned())
        r.fail("panel.seed", "expected a whole number >= 0, got " + json_described(*seed));
      else
        d.coat.seed = seed->get<std::uint64_t>();
    }
    r.number(panel, "panel", "patch_side", kPatchSide, d.coat.patch_side_m);
  }
  if (const Json* varnish = r.sub_object(top, "", "varnish", kVarnishKeys)) {
    r.number(varnish, "varnish", "thickness", kNonNegative, d.coat.varnish.thickness_m);
    r.numbers(varnish, "varnish", "absorption", kNonNegative, d.coat.varnish.absorption_per_m, kRgb);
    r.number(varnish, "varnish", "ior", kIndex, d.coat.varnish.index_of_refraction);
  }
  r.colour(top, "", "ground", d.coat.ground_colour);
  if (const Json* layers = r.array(top, "", "layers", 1, kMaxNashijiLayers, "layers")) {
    // Given layers start from NashijiLayer{}, not from the default coat's layer of the same index: a layer
    // reads the same wherever it stands in the list.
    d.coat.layers.assign(layers->size(), NashijiLayer{});
    for (std::size_t i = 0; i < layers->size(); ++i)
      read_layer(r, (*layers)[i], JsonReader::element("layers", i), d.size_m, d.coat.layers[i]);
  }
  if (r.failed()) return r.error();
  if (Status s = validate(d.coat, d.size_m.x * d.size_m.y, flake_budget); !s) return in_file_terms(file, s.error());
  return d;
}

Result<NashijiDescription> read_nashiji(const fs::path& file, std::size_t flake_budget) {
  Result<std::string> text = read_input_text(file, kMaxNashijiFileBytes, "a nashiji description");
  if (!text) return text.error();
  return parse_nashiji(*text, file, flake_budget);
}

Status write_nashiji(const NashijiDescription& d, const fs::path& file) {
  const fs::path folder = file.parent_path();
  const std::string stem = file.stem().string();
  // The description and its pictures appear together or not at all, the description last so that a kiosk
  // reloading it never finds a picture missing; a destination that cannot be written is found before any is.
  if (Result<fs::path> at = output_destination(file); !at) return at.error();
  AtomicFileSet files;
  Out doc;
  doc["format"] = kNashijiFormat;
  Out panel;
  panel["size"] = Out::array({d.size_m.x, d.size_m.y});
  if (d.motif || !d.motif_file.empty()) {
    fs::path motif = d.motif_file;
    if (motif.empty()) {
      motif = folder / (stem + "-motif.png");
      if (Status s = files.write(motif, [&](const fs::path& at) { return write_picture(at, *d.motif); }); !s) return s;
    }
    panel["motif"] = written_path(motif, folder);
    panel["motif_brdf"] = d.motif_brdf;
  }
  panel["seed"] = d.coat.seed;
  panel["patch_side"] = d.coat.patch_side_m;
  doc["panel"] = panel;
  const TopVarnish& v = d.coat.varnish;
  doc["varnish"] = {
      {"thickness", v.thickness_m}, {"absorption", triple(v.absorption_per_m)}, {"ior", v.index_of_refraction}};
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
        auto [it, added] =
            written.try_emplace(picture, folder / (stem + "-density-" + std::to_string(written.size()) + ".png"));
        if (added)
          if (Status s = files.write(it->second, [&](const fs::path& at) { return write_picture(at, *picture); }); !s)
            return s;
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
  const auto bytes = std::as_bytes(std::span(text.data(), text.size()));
  if (Status s = files.write(file, [&](const fs::path& at) { return write_file_atomically(at, bytes); }); !s) return s;
  return files.commit();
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
