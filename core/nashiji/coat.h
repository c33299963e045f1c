// The description of a nashiji coat (paper §2.2, §2.4, §5): on the dark urushi ground, several layers of
// clear lacquer, each sprinkled with gold, silver or electrum flakes "while it is still wet", then a top
// varnish, "transparent and yellowish". Every flake distribution is a setting here — density (optionally
// shaped by a grey density map, so nashiji ground and makie motifs share a piece), depth within the layer,
// size, tilt and alloy — "random according to user defined distribution functions" (§5). distribution.h turns
// a coat into flakes.
//
// Heights follow flake.h's slab frame: z = 0 on the ground, layer 0 lies on it, each layer on the one below,
// the varnish on top. Lengths are metres, angles radians, absorption coefficients per metre (Beer–Lambert: a
// path of length s in the medium transmits exp(−σ s) per RGB channel). Colours are linear RGB.
//
// How a flake is made to fit its layer (the rule `validate` checks against): a flake's vertical half-extent
// is taken as that of its bounding box [±a, ±b, ±c] as tilted, h = sin θ (a |cos Δ| + b |sin Δ|) + c cos θ (θ
// its tilt, Δ its in-plane rotation relative to the tilt's azimuth); the superellipsoid lies inside that box,
// so the bound is safe. A flake steeper than its layer allows (2h > thickness) is laid flatter — in wet
// lacquer thinner than a flake is wide, the flake cannot stand up — and a flake thicker than its layer even
// when flat (2c > thickness, far in the size distribution's tail) is scaled down to fit. The flake's centre
// then lies at its depth fraction within [bottom + h, top − h]. `validate` refuses layers where fitting would
// be more than a correction of the tails: the median flake tilted by σ with its long axis along the tilt must
// fit (2h ≤ thickness), and so must the 99.9th-percentile flake lying flat (kSizeTailQuantileSigmas).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/nashiji/flake.h"

namespace urushi {

// A grey map scaling a layer's flake density across the piece. Its grey value is the mean of R, G and B read
// as data (8-bit files are rescaled to [0, 1], no sRGB decoding; see image_io.h), sampled bilinearly with
// texel centres at (i + ½)/width and clamped at the edges. The map spans the slab rectangle [0, extent.x] ×
// [0, extent.y] (metres; for meshes, the piece's UV scale), v = y / extent.y = 0 at the image's BOTTOM row as
// GL's texture convention, so a map painted over the piece's UV layout lines up. The layer's density at (x,
// y) is density_per_m2 × map(x, y): white keeps the full density, black sprinkles nothing (values above 1,
// from OpenEXR, multiply it).
struct DensityMapSource {
  std::variant<std::filesystem::path, std::shared_ptr<const ImageRgbaF>> image;  // a file or a picture in memory
  glm::dvec2 extent_m{0.1, 0.1};  // metres of slab covered by the whole image, both > 0
};

// Where a flake's centre lies within its layer, as a fraction f of the height range in which that flake fits:
// f = 0 rests it on the layer below, f = 1 touches the layer's top. Settled flakes are kTruncatedNormal about
// 0.
enum class DepthModel : std::uint8_t {
  kUniform,          // f ~ U[0, 1]
  kTruncatedNormal,  // f ~ N(mean, spread²) truncated to [0, 1]
};

struct DepthDistribution {
  DepthModel model = DepthModel::kUniform;
  double mean = 0.5;    // kTruncatedNormal only: the preferred height as a fraction of the range, [0, 1]
  double spread = 0.2;  // kTruncatedNormal only: σ as a fraction of the range, > 0
};

// Flake sizes: the half-width a along the flake's long axis is log-normal, ln a ~ N(ln median_half_width,
// sigma_ln²) — the usual law for ground metal powders (the spread is multiplicative: σ = 0.3 puts two thirds
// of flakes within ×/÷ 1.35 of the median); b and c follow a by fixed ratios.
struct FlakeSize {
  double median_half_width_m = 0.15e-3;  // a's median, metres, > 0 (nashiji powders: 0.05–0.5 mm half-width)
  double sigma_ln = 0.3;                 // σ of ln a, ≥ 0 (0: all flakes the median size)
  double aspect = 0.7;                   // b / a, in (0, 1]
  double thickness_ratio = 0.03;         // c / a, in (0, 1]; beaten flakes are 1–5 % as thick as wide
};

// Tilt of the flake's normal from the local surface normal: the angle θ ~ |N(0, σ²)| truncated at 90° (a
// half-normal; σ is then the RMS tilt, since E[θ²] = σ² before the truncation), azimuth of the tilt uniform
// in [0, 2π), and the in-plane rotation of the platelet about its own normal uniform in [0, 2π).
struct FlakeTilt {
  double sigma_rad = 0.21;  // ≈ 12°, ≥ 0 and ≤ π/2 (0: every flake parallel to the surface)
};

// Relative frequencies of the three metals, each ≥ 0, not all 0 (normalised when used).
struct AlloyMix {
  double gold = 1.0;
  double silver = 0.0;
  double electrum = 0.0;  // gold with a little silver, "a faint bluish green tinge" (§2.2)
};

// One clear layer of urushi with the flakes sprinkled into it.
struct NashijiLayer {
  double thickness_m = 0.25e-3;                 // > 0; hand-applied nashiji layers are 0.1–0.3 mm
  double density_per_m2 = 4.0e6;                // flakes per m² of surface (4 per mm²), ≥ 0 (0: a clear layer)
  std::optional<DensityMapSource> density_map;  // none: density_per_m2 everywhere
  DepthDistribution depth;
  FlakeSize size;
  FlakeTilt tilt;
  AlloyMix alloy;
  FlakeShape shape;                           // superellipsoid exponents e1, e2 > 0 (flake.h)
  glm::vec3 absorption_per_m{150, 300, 900};  // σ_a per RGB, ≥ 0; faintly yellow, as clear urushi
  double index_of_refraction = 1.5;           // in [1, 3]; cured urushi ≈ 1.5
};

struct TopVarnish {
  double thickness_m = 0.1e-3;                 // ≥ 0 (0: the top layer is the surface)
  glm::vec3 absorption_per_m{300, 600, 2000};  // ≥ 0; "transparent and yellowish" (§2.2)
  double index_of_refraction = 1.5;            // in [1, 3]
};

struct NashijiCoat {
  std::vector<NashijiLayer> layers;  // from the ground up, at most kMaxNashijiLayers
  TopVarnish varnish;
  glm::vec3 ground_colour{0.03f, 0.015f, 0.01f};  // the dark urushi ground's linear albedo, each in [0, 1]
  std::uint64_t seed = 1;
  // Flakes are generated per square patch of this side (metres, > 0): a patch's flakes depend only on the
  // seed, the layer and the patch's indices, so any region can be regenerated alone (distribution.h).
  double patch_side_m = 1e-3;
};

inline constexpr std::size_t kMaxNashijiLayers = 255;  // Flake::layer is one byte

// Budget. A flake costs sizeof(Flake) in the list plus what the tracer's index over it needs (flake_field.h):
// a copy of its test record in each of the 2–4 cells it overlaps, in part-filled blocks of four — measured
// 300–350 bytes per flake from 1e5 to 1e6 flakes on the built-in lid (docs/nashiji.md) — taken as 352.
inline constexpr std::size_t kTracerIndexBytesPerFlake = 352;
inline constexpr std::size_t kBytesPerFlake = sizeof(Flake) + kTracerIndexBytesPerFlake;
inline constexpr std::size_t kDefaultFlakeBudget = 5'000'000;  // ≈ 2 GB with the index: a kiosk's share

// Time. Generating the flakes visits every patch of every layer, empty or not, and draws a patch's flakes at the
// density map's maximum before thinning them to the map (distribution.h): a coat whose flake count is within
// budget can still ask for days of work through a tiny patch_side (2.5e-6 m cut a panel into 10⁹ patches) or a
// map that is black but for one pixel. So validate bounds both: at most kMaxPatchVisits patches over all layers
// (about 0.3 µs each on one core of an x86-64 kiosk: ≈ 3 s at worst), and at most kDrawnFlakesPerBudget times
// the flake budget drawn before thinning.
inline constexpr double kMaxPatchVisits = 1e7;
inline constexpr double kDrawnFlakesPerBudget = 4;
// The smallest median flake half-width: below it float coordinates cannot place a flake (a 1e-300 m flake is 0
// as a float and made the tracer's index loop forever); real powders are 50 µm and up.
inline constexpr double kMinFlakeHalfWidth = 1e-6;

// validate refuses a layer when its flakes at this many σ up the size distribution (the 99.9th percentile,
// median·e^(3.09σ)) would be thicker than the layer even lying flat: fitting them would distort the sizes.
inline constexpr double kSizeTailQuantileSigmas = 3.09;

// A sensible nashiji: three layers of 0.25 mm with gold flakes of 0.15 mm median half-width, c/a = 0.03, tilt
// σ = 12°, a little electrum in the upper layers, under 0.1 mm of yellowish varnish.
NashijiCoat default_nashiji_coat();

// The height of layer `layer`'s bottom above the ground (sum of the layers below), and the coat's total
// thickness including the varnish.
double layer_bottom_m(const NashijiCoat& coat, std::size_t layer);
double coat_thickness_m(const NashijiCoat& coat);

// A density map as loaded and checked: grey values ≥ 0, finite, not all 0.
class DensityMap {
 public:
  DensityMap(std::vector<float> grey, int width, int height, glm::dvec2 extent_m);

  double at(double x_m, double y_m) const;  // bilinear, clamped at the edges (see DensityMapSource)
  double max() const { return max_; }
  double mean() const { return mean_; }

 private:
  std::vector<float> grey_;  // row 0 at the bottom (v = 0)
  int width_, height_;
  glm::dvec2 extent_m_;
  double max_ = 0.0, mean_ = 0.0;
};

// Reads (if a file) and checks a map; `where` names the setting in errors ("nashiji layers[1].density_map").
Result<DensityMap> load_density_map(const DensityMapSource& source, const std::string& where);

// One-line errors, before any work, naming the layer and the setting: thicknesses ≤ 0, negative densities,
// distributions out of range, flakes that cannot fit their layer (see the header comment), shape exponents ≤
// 0, a density map that cannot be read, and an expected flake count over `area_m2` — Σ over layers of density
// × area × mean(map) — beyond `flake_budget` flakes (kBytesPerFlake each), and a coat whose generation would take
// beyond the time bounds above.
Status validate(const NashijiCoat& coat, double area_m2, std::size_t flake_budget = kDefaultFlakeBudget);

// The expected number of flakes of a layer over `area_m2` whose density map has mean `map_mean` (1 without
// one).
double expected_flake_count(const NashijiLayer& layer, double area_m2, double map_mean);

}  // namespace urushi
