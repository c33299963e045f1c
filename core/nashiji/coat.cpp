#include "core/nashiji/coat.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/image/image_io.h"

namespace urushi {
namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

std::string millimetres(double metres) {
  return number(metres * 1e3) + " mm";
}

std::string degrees(double radians) {
  return number(radians * 180.0 / std::numbers::pi) + "°";
}

bool finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Keeps the first broken rule, so validate reads as the list of rules and reports one line.
struct Checks {
  std::string where, problem;
  void require(bool holds, const std::string& setting, const std::string& what) {
    if (problem.empty() && !holds) {
      where = setting;
      problem = what;
    }
  }
  Status status() const { return problem.empty() ? Status{} : Status{error_at(where, problem)}; }
};

void check_absorption_and_index(Checks& checks, const std::string& prefix, glm::vec3 absorption, double index) {
  checks.require(finite(absorption) && absorption.x >= 0 && absorption.y >= 0 && absorption.z >= 0,
                 prefix + ".absorption_per_m",
                 "must be ≥ 0 per channel, got (" + number(absorption.x) + ", " + number(absorption.y) + ", " +
                     number(absorption.z) + ")");
  checks.require(index >= 1.0 && index <= 3.0, prefix + ".index_of_refraction",
                 "must be in [1, 3] (urushi ≈ 1.5), got " + number(index));
}

// The vertical half-extent of a flake's tilted bounding box with its long axis along the tilt (the worst
// in-plane rotation), as coat.h defines it.
double tilted_half_height(double a, double c, double tilt) {
  return std::sin(tilt) * a + std::cos(tilt) * c;
}

void check_layer(Checks& checks, const NashijiLayer& layer, std::size_t index) {
  const std::string p = "nashiji layers[" + std::to_string(index) + "]";
  checks.require(std::isfinite(layer.thickness_m) && layer.thickness_m > 0, p + ".thickness_m",
                 "must be > 0, got " + number(layer.thickness_m));
  checks.require(std::isfinite(layer.density_per_m2) && layer.density_per_m2 >= 0, p + ".density_per_m2",
                 "must be ≥ 0, got " + number(layer.density_per_m2));
  if (layer.depth.model == DepthModel::kTruncatedNormal) {
    checks.require(layer.depth.mean >= 0 && layer.depth.mean <= 1, p + ".depth.mean",
                   "must be a fraction of the layer in [0, 1], got " + number(layer.depth.mean));
    checks.require(std::isfinite(layer.depth.spread) && layer.depth.spread > 0, p + ".depth.spread",
                   "must be > 0 (a fraction of the layer), got " + number(layer.depth.spread));
  }
  const FlakeSize& size = layer.size;
  checks.require(std::isfinite(size.median_half_width_m) && size.median_half_width_m >= kMinFlakeHalfWidth,
                 p + ".size.median_half_width_m",
                 "must be ≥ " + number(kMinFlakeHalfWidth) + " m (1 µm), got " + number(size.median_half_width_m));
  checks.require(size.sigma_ln >= 0 && size.sigma_ln <= 2, p + ".size.sigma_ln",
                 "must be in [0, 2] (σ of ln a), got " + number(size.sigma_ln));
  checks.require(size.aspect > 0 && size.aspect <= 1, p + ".size.aspect",
                 "must be b/a in (0, 1], got " + number(size.aspect));
  checks.require(size.thickness_ratio > 0 && size.thickness_ratio <= 1, p + ".size.thickness_ratio",
                 "must be c/a in (0, 1], got " + number(size.thickness_ratio));
  checks.require(layer.tilt.sigma_rad >= 0 && layer.tilt.sigma_rad <= std::numbers::pi / 2, p + ".tilt.sigma_rad",
                 "must be in [0, π/2], got " + number(layer.tilt.sigma_rad));
  const AlloyMix& mix = layer.alloy;
  checks.require(
      mix.gold >= 0 && mix.silver >= 0 && mix.electrum >= 0 && std::isfinite(mix.gold + mix.silver + mix.electrum),
      p + ".alloy", "weights must be ≥ 0");
  checks.require(mix.gold + mix.silver + mix.electrum > 0, p + ".alloy", "weights are all 0: no metal to sprinkle");
  checks.require(std::isfinite(layer.shape.e1) && layer.shape.e1 > 0, p + ".shape.e1",
                 "must be > 0, got " + number(layer.shape.e1));
  checks.require(std::isfinite(layer.shape.e2) && layer.shape.e2 > 0, p + ".shape.e2",
                 "must be > 0, got " + number(layer.shape.e2));
  check_absorption_and_index(checks, p, layer.absorption_per_m, layer.index_of_refraction);
  if (!checks.problem.empty()) return;

  // Fit (coat.h): the size tail must fit lying flat, and the median flake at the typical tilt must fit.
  const double tail_a = size.median_half_width_m * std::exp(kSizeTailQuantileSigmas * size.sigma_ln);
  const double tail_thickness = 2 * size.thickness_ratio * tail_a;
  checks.require(tail_thickness <= layer.thickness_m, p + ".thickness_m",
                 millimetres(layer.thickness_m) + " is thinner than its largest flakes (99.9th percentile, a = " +
                     millimetres(tail_a) + ", are " + millimetres(tail_thickness) + " thick)");
  const double a = size.median_half_width_m;
  const double height = 2 * tilted_half_height(a, size.thickness_ratio * a, layer.tilt.sigma_rad);
  checks.require(height <= layer.thickness_m, p + ".thickness_m",
                 millimetres(layer.thickness_m) + " cannot hold flakes of median half-width " + millimetres(a) +
                     " tilted by " + degrees(layer.tilt.sigma_rad) + " (they stand " + millimetres(height) + " high)");
}

}  // namespace

NashijiCoat default_nashiji_coat() {
  NashijiCoat coat;
  coat.layers.resize(3);
  // Nashiji is built from coarse flakes deep down to finer ones near the top, which sharpens the depth
  // impression (§2.4); the upper layers carry some electrum for the paler, greenish sparkle.
  coat.layers[0].size.median_half_width_m = 0.2e-3;
  coat.layers[0].density_per_m2 = 3.0e6;
  coat.layers[1].alloy = {0.8, 0.0, 0.2};
  coat.layers[2].size.median_half_width_m = 0.1e-3;
  coat.layers[2].density_per_m2 = 6.0e6;
  coat.layers[2].alloy = {0.7, 0.1, 0.2};
  return coat;
}

double layer_bottom_m(const NashijiCoat& coat, std::size_t layer) {
  assert(layer <= coat.layers.size());
  double z = 0;
  for (std::size_t i = 0; i < layer; ++i) z += coat.layers[i].thickness_m;
  return z;
}

double coat_thickness_m(const NashijiCoat& coat) {
  return layer_bottom_m(coat, coat.layers.size()) + coat.varnish.thickness_m;
}

DensityMap::DensityMap(std::vector<float> grey, int width, int height, glm::dvec2 extent_m)
    : grey_(std::move(grey)), width_(width), height_(height), extent_m_(extent_m) {
  assert(width_ > 0 && height_ > 0 && grey_.size() == static_cast<std::size_t>(width_) * height_);
  double sum = 0;
  for (float g : grey_) {
    max_ = std::max(max_, static_cast<double>(g));
    sum += g;
  }
  mean_ = sum / static_cast<double>(grey_.size());
}

double DensityMap::at(double x_m, double y_m) const {
  // Texel centres at (i + ½)/width: the map's picture is the piece's UV layout, sampled as a texture would
  // be.
  const double fx = std::clamp(x_m / extent_m_.x * width_ - 0.5, 0.0, width_ - 1.0);
  const double fy = std::clamp(y_m / extent_m_.y * height_ - 0.5, 0.0, height_ - 1.0);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const int x1 = std::min(x0 + 1, width_ - 1), y1 = std::min(y0 + 1, height_ - 1);
  const double tx = fx - x0, ty = fy - y0;
  auto g = [&](int x, int y) { return static_cast<double>(grey_[static_cast<std::size_t>(y) * width_ + x]); };
  return (g(x0, y0) * (1 - tx) + g(x1, y0) * tx) * (1 - ty) + (g(x0, y1) * (1 - tx) + g(x1, y1) * tx) * ty;
}

Result<DensityMap> load_density_map(const DensityMapSource& source, const std::string& where) {
  if (!(source.extent_m.x > 0 && source.extent_m.y > 0 && std::isfinite(source.extent_m.x + source.extent_m.y)))
    return error_at(where + ".extent_m", "must be > 0 in both directions, got (" + number(source.extent_m.x) + ", " +
                                             number(source.extent_m.y) + ")");
  ImageRgbaF loaded;
  const ImageRgbaF* image = nullptr;
  if (const auto* path = std::get_if<std::filesystem::path>(&source.image)) {
    Result<ImageRgbaF> read = read_image_float(*path);
    if (!read) return error_at(where, read.error().message);
    loaded = std::move(read).value();
    image = &loaded;
  } else {
    image = std::get<std::shared_ptr<const ImageRgbaF>>(source.image).get();
    if (image == nullptr || image->empty()) return error_at(where, "the in-memory picture is empty");
  }
  std::vector<float> grey;
  grey.reserve(image->size());
  for (int y = image->height() - 1; y >= 0; --y) {  // bottom row first: v = 0 there
    for (const RgbaF& p : image->row(y)) {
      const float g = (p.r + p.g + p.b) / 3.0f;
      if (!std::isfinite(g) || g < 0)
        return error_at(where, "has a negative or non-finite grey value at pixel (" +
                                   std::to_string(&p - image->row(y).data()) + ", " + std::to_string(y) + ")");
      grey.push_back(g);
    }
  }
  DensityMap map(std::move(grey), image->width(), image->height(), source.extent_m);
  if (map.max() <= 0) return error_at(where, "is black everywhere: it would sprinkle no flakes");
  return map;
}

double expected_flake_count(const NashijiLayer& layer, double area_m2, double map_mean) {
  return layer.density_per_m2 * area_m2 * map_mean;
}

Status validate(const NashijiCoat& coat, double area_m2, std::size_t flake_budget) {
  Checks checks;
  checks.require(!coat.layers.empty(), "nashiji layers", "none given: a nashiji coat needs at least one layer");
  checks.require(coat.layers.size() <= kMaxNashijiLayers, "nashiji layers",
                 std::to_string(coat.layers.size()) + " given, at most " + std::to_string(kMaxNashijiLayers));
  checks.require(std::isfinite(area_m2) && area_m2 > 0, "nashiji area", "must be > 0 m², got " + number(area_m2));
  checks.require(std::isfinite(coat.patch_side_m) && coat.patch_side_m > 0, "nashiji patch_side_m",
                 "must be > 0, got " + number(coat.patch_side_m));
  if (!checks.problem.empty()) return checks.status();
  // Patches are visited one by one, in every layer; a side far below the flakes' spacing only wastes time.
  const double patch_visits =
      area_m2 / (coat.patch_side_m * coat.patch_side_m) * static_cast<double>(coat.layers.size());
  checks.require(patch_visits <= kMaxPatchVisits, "nashiji patch_side_m",
                 millimetres(coat.patch_side_m) + " cuts the piece into " + number(patch_visits) +
                     " patches over its layers, over the bound of " + number(kMaxPatchVisits));
  checks.require(std::isfinite(coat.varnish.thickness_m) && coat.varnish.thickness_m >= 0,
                 "nashiji varnish.thickness_m", "must be ≥ 0, got " + number(coat.varnish.thickness_m));
  check_absorption_and_index(checks, "nashiji varnish", coat.varnish.absorption_per_m,
                             coat.varnish.index_of_refraction);
  const glm::vec3 g = coat.ground_colour;
  checks.require(
      finite(g) && glm::all(glm::greaterThanEqual(g, glm::vec3(0))) && glm::all(glm::lessThanEqual(g, glm::vec3(1))),
      "nashiji ground_colour", "must be a linear albedo in [0, 1] per channel");
  for (std::size_t i = 0; i < coat.layers.size(); ++i) check_layer(checks, coat.layers[i], i);
  if (!checks.problem.empty()) return checks.status();

  double expected = 0, drawn = 0;
  for (std::size_t i = 0; i < coat.layers.size(); ++i) {
    const NashijiLayer& layer = coat.layers[i];
    double mean = 1.0, max = 1.0;
    if (layer.density_map) {
      Result<DensityMap> map =
          load_density_map(*layer.density_map, "nashiji layers[" + std::to_string(i) + "].density_map");
      if (!map) return map.error();
      mean = map->mean();
      max = map->max();
    }
    expected += expected_flake_count(layer, area_m2, mean);
    // A patch larger than the piece is drawn whole and cut to the piece afterwards.
    drawn += layer.density_per_m2 * max * std::max(area_m2, coat.patch_side_m * coat.patch_side_m);
  }
  if (expected > static_cast<double>(flake_budget))
    return error_at("nashiji", "about " + number(expected) + " flakes expected over " + number(area_m2) +
                                   " m² (density × area × map mean, summed over layers), over the budget of " +
                                   number(static_cast<double>(flake_budget)) + " flakes (" +
                                   number(static_cast<double>(flake_budget) * kBytesPerFlake / 1e9) + " GB at " +
                                   std::to_string(kBytesPerFlake) + " bytes per flake with the tracer's index)");
  const double drawn_budget = kDrawnFlakesPerBudget * static_cast<double>(flake_budget);
  if (drawn > drawn_budget)
    return error_at("nashiji", "about " + number(drawn) +
                                   " flakes drawn before thinning (density × density map maximum × area, or × "
                                   "patch_side² where a patch is larger than the piece), over " +
                                   number(drawn_budget) + " (" + number(kDrawnFlakesPerBudget) +
                                   " times the flake budget)");
  return {};
}

}  // namespace urushi
