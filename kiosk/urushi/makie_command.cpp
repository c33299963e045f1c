#include "kiosk/urushi/makie_command.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>

#include "core/base/atomic_file.h"
#include "core/base/thread_pool.h"
#include "core/image/exr.h"
#include "core/image/image_io.h"
#include "core/image/png.h"
#include "core/makie/basis.h"
#include "core/makie/decompose.h"
#include "core/makie/photo.h"
#include "core/makie/texture.h"
#include "kiosk/common/args.h"
#include "kiosk/common/budgets.h"
#include "kiosk/urushi/progress.h"

namespace urushi::cli {
namespace {

// The reflectance of a gold or silver finish in its strongest channel: what stands in for a white reference when
// an HDR photo comes without one.
constexpr float kMetalReflectance = 0.9f;

constexpr const char* kUsage =
    "usage: urushi makie --photo FILE (--urushi… ) (--metal… ) --out TEXTURE.png [options]\n"
    "\n"
    "Decomposes a photo of a makie item into the RGBA texture of paper section 4.2: alpha = p, the fraction "
    "of\n"
    "metal (Eq. 4: p = min_l T'_l / m'_l with T' = A^-1 T, m' = A^-1 m, A = [c1 c2 c3]), RGB = the residual\n"
    "T - p m, the coloured urushi, which the kiosk shades as a Lambertian reflectance.\n"
    "\n"
    "  --photo FILE          the item: OpenEXR (linear radiance; alpha 0 = flagged by the HDR merge) or an\n"
    "                        8/16-bit PNG or JPEG, linearised by --gamma\n"
    "  --gamma srgb|G        transfer curve of PNG/JPEG photos and samples: the sRGB curve (default) or "
    "code^G\n"
    "  --urushi R,G,B        a coloured urushi's colour c_l, linear RGB\n"
    "  --urushi-sample FILE  ... or the robust mean of a photo of its sample board\n"
    "  --urushi-rect X,Y,W,H ... or of a rectangle of the item photo (pixels, y = 0 at the top)\n"
    "                        one to three urushi colours in any mix of the three forms, numbered in order\n"
    "  --metal R,G,B | --metal-sample FILE | --metal-rect X,Y,W,H   the metal's colour m, likewise (once)\n"
    "  --white R,G,B | --white-sample FILE | --white-rect X,Y,W,H   a white reference under the same light: "
    "the\n"
    "                        residual is divided by it (reflectance, white-balanced) before encoding\n"
    "  --exposure EV         instead of a white: the residual times 2^EV (default for PNG/JPEG photos: 0,\n"
    "                        photo units unchanged; for OpenEXR radiance, whose units are the camera's, the\n"
    "                        metal's strongest channel is taken as 90% of white)\n"
    "  --max-condition K     refuse colour bases worse conditioned than K (default 50, about 2.3 degrees\n"
    "                        between two colours)\n"
    "  --out FILE.png        the texture: RGB = residual in sRGB, alpha = p (linear)\n"
    "  --exr FILE.exr        also the texture in linear float (same scaled residual, alpha = p)\n"
    "  --preview FILE.png    photo, alpha and residual side by side, labelled, with the colours used\n"
    "  --threads N           threads, 0 = one per core (default 0)\n"
    "  --max-megapixels N    the largest photo or sample read, in megapixels (default 67, 2^26 pixels)\n"
    "  --memory-budget-mb N  refuse a photo whose texture, EXR and preview need more memory than this\n"
    "                        (default 4096)\n"
    "\n"
    "Robust mean: per channel, the mean of the middle half of the sample's pixels, skipping clipped (top "
    "code)\n"
    "and flagged (alpha 0) pixels. With fewer than three urushi colours the basis is completed by vectors "
    "no\n"
    "urushi reaches (see core/makie/basis.h). Metal outside the cone of the urushi colours is reported and "
    "Eq. 4\n"
    "then uses only the components where m' > 0.\n";

// The colour options that may repeat (one to three urushi); everything else goes through Args.
constexpr const char* kUrushiForms[] = {"urushi", "urushi-sample", "urushi-rect"};

struct ColourSource {
  std::string option;  // "urushi-rect", "metal", ...
  std::string value;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(), [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(b)) == a;
         });
}

// Comma-separated numbers; nullopt unless exactly `count` finite ones.
template <class T>
std::optional<std::vector<T>> parse_list(const std::string& text, std::size_t count) {
  std::vector<T> out;
  const char* p = text.data();
  const char* end = p + text.size();
  while (true) {
    T v{};
    auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || next == p) return std::nullopt;
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) return std::nullopt;
    }
    out.push_back(v);
    p = next;
    if (p == end) break;
    if (*p != ',') return std::nullopt;
    ++p;
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

struct Loader {
  std::string command;
  TransferCurve transfer;
  std::int64_t max_pixels;
  const ImageRgbaF* photo;
  std::string photo_path;

  Error fail(const ColourSource& s, const std::string& problem) const {
    return Error{command + ": --" + s.option + " " + s.value + ": " + problem};
  }

  // The colour a --X, --X-sample or --X-rect option names, linear RGB.
  Result<glm::vec3> colour(const ColourSource& s) const {
    const bool sample = ends_with(s.option, "-sample"), rect = ends_with(s.option, "-rect");
    if (sample) {
      auto image = read_linear_photo(s.value, transfer, max_pixels);
      if (!image) return Error{command + ": --" + s.option + " " + image.error().message};
      return robust_mean(*image, std::nullopt, command + ": --" + s.option + " " + s.value);
    }
    if (rect) {
      auto v = parse_list<int>(s.value, 4);
      if (!v) return fail(s, "expects X,Y,W,H (whole numbers)");
      return robust_mean(*photo, PixelRect{(*v)[0], (*v)[1], (*v)[2], (*v)[3]},
                         command + ": --" + s.option + " " + s.value + " in " + photo_path);
    }
    // A typed colour: strict about the problems a typo causes.
    auto v = parse_list<float>(s.value, 3);  // NaN and infinity are refused here
    if (!v) return fail(s, "expects three finite numbers R,G,B (linear)");
    const glm::vec3 c((*v)[0], (*v)[1], (*v)[2]);
    if (c.x < 0 || c.y < 0 || c.z < 0) return fail(s, "a colour cannot be negative");
    if (c.x + c.y + c.z <= 0) return fail(s, "a colour cannot be black");
    return c;
  }
};

// What `urushi makie` was asked for, checked; the photo is not read yet.
struct MakieOptions {
  std::string photo, out, exr, preview;
  std::vector<ColourSource> urushi;  // one to three, in order
  ColourSource metal;
  std::optional<ColourSource> white;
  bool exposure_given = false;
  float exposure = 0.0f;  // EV
  int threads = 0;
  float max_condition = kMaxMakieCondition;
  TransferCurve transfer;
  std::int64_t max_pixels = 0;
  int memory_budget_mb = 0;
  ImageFormat format = ImageFormat::Png;
};

Result<MakieOptions> read_makie_options(const std::string& command, const std::vector<std::string>& argv) {
  MakieOptions o;
  // Pull the repeatable urushi options out (in order) before Args, which allows each option once.
  std::vector<std::string> rest;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const bool repeatable = std::any_of(std::begin(kUrushiForms), std::end(kUrushiForms),
                                        [&](const char* f) { return argv[i] == std::string("--") + f; });
    if (!repeatable) {
      rest.push_back(argv[i]);
      continue;
    }
    if (i + 1 >= argv.size()) return Error{command + ": " + argv[i] + " needs a value"};
    o.urushi.push_back({argv[i].substr(2), argv[i + 1]});
    ++i;
  }
  auto args = Args::parse(
      command, rest,
      {"photo", "gamma", "metal", "metal-sample", "metal-rect", "white", "white-sample", "white-rect", "exposure",
       "max-condition", "out", "exr", "preview", "threads", "max-megapixels", "memory-budget-mb"},
      {});
  if (!args) return args.error();
  auto max_pixels = pixel_budget_option(*args);
  if (!max_pixels) return max_pixels.error();
  o.max_pixels = *max_pixels;
  auto budget = output_budget_option(*args);
  if (!budget) return budget.error();
  o.memory_budget_mb = *budget;
  o.photo = args->text("photo").value_or("");
  o.out = args->text("out").value_or("");
  o.exr = args->text("exr").value_or("");
  o.preview = args->text("preview").value_or("");
  if (o.photo.empty()) return Error{command + ": --photo FILE is required"};
  if (o.out.empty()) return Error{command + ": --out FILE.png is required"};
  if (!ends_with(o.out, ".png")) return args->error("out", "'" + o.out + "' must end in .png");
  if (!o.exr.empty() && !ends_with(o.exr, ".exr")) return args->error("exr", "'" + o.exr + "' must end in .exr");
  if (!o.preview.empty() && !ends_with(o.preview, ".png"))
    return args->error("preview", "'" + o.preview + "' must end in .png");
  if (o.urushi.empty() || o.urushi.size() > 3)
    return Error{command + ": give one to three urushi colours (--urushi, --urushi-sample or --urushi-rect), got " +
                 std::to_string(o.urushi.size())};
  auto pick_one = [&](const std::string& name, bool required) -> Result<std::optional<ColourSource>> {
    std::optional<ColourSource> found;
    for (const std::string& form : {name, name + "-sample", name + "-rect"})
      if (auto v = args->text(form)) {
        if (found)
          return Error{command + ": give only one of --" + name + ", --" + name + "-sample, --" + name + "-rect"};
        found = ColourSource{form, *v};
      }
    if (!found && required)
      return Error{command + ": the metal's colour is required (--metal, --metal-sample or --metal-rect)"};
    return found;
  };
  auto metal = pick_one("metal", true);
  if (!metal) return metal.error();
  o.metal = **metal;
  auto white = pick_one("white", false);
  if (!white) return white.error();
  o.white = *white;
  o.exposure_given = args->text("exposure").has_value();
  if (o.white && o.exposure_given) return args->error("exposure", "and a white reference exclude each other");
  auto threads = args->integer("threads", 0, 0, 256);
  if (!threads) return threads.error();
  auto exposure = args->number("exposure", 0.0f, -64.0f, 64.0f);
  if (!exposure) return exposure.error();
  auto max_condition = args->number("max-condition", kMaxMakieCondition, 1.0f, 1e6f);
  if (!max_condition) return max_condition.error();
  o.threads = *threads;
  o.exposure = *exposure;
  o.max_condition = *max_condition;

  auto transfer = parse_transfer_curve(command + ": --gamma", args->text("gamma").value_or("srgb"));
  if (!transfer) return transfer.error();
  o.transfer = *transfer;
  auto format = detect_image_format(o.photo);
  if (!format) return error_at(command + ": --photo", format.error().message);
  o.format = *format;
  if (o.format == ImageFormat::OpenExr && args->text("gamma"))
    return args->error("gamma", "applies to PNG/JPEG photos; " + o.photo + " is OpenEXR, linear already");
  return o;
}

// The colours the options name (linear RGB) and the scale of the texture: one over the white reference, the
// exposure given, or for a merged radiance photo the metal standing in for white.
struct MeasuredColours {
  MakieColours colours;
  glm::vec3 scale{1.0f};
};

Result<MeasuredColours> measure_colours(const std::string& command, const MakieOptions& o, const ImageRgbaF& photo) {
  const Loader loader{command, o.transfer, o.max_pixels, &photo, o.photo};
  MeasuredColours m;
  for (const ColourSource& s : o.urushi) {
    auto c = loader.colour(s);
    if (!c) return c.error();
    m.colours.urushi.push_back(*c);
  }
  auto metal = loader.colour(o.metal);
  if (!metal) return metal.error();
  m.colours.metal = *metal;
  m.scale = glm::vec3(std::exp2(o.exposure));
  if (o.white) {
    auto white = loader.colour(*o.white);
    if (!white) return white.error();
    if (!(white->x > 0 && white->y > 0 && white->z > 0))
      return loader.fail(*o.white, "a white reference needs every channel above zero");
    m.scale = 1.0f / *white;
  } else if (!o.exposure_given && o.format == ImageFormat::OpenExr) {
    // A merged radiance image is in the camera's arbitrary units (Debevec's g(mid) = 0), where "unchanged"
    // means nothing: without a white reference the metal sample stands in for one. Gold and silver finishes
    // reflect about 90 % in their strongest channel, so that channel is taken as 0.9 of white — one factor for
    // all channels, which keeps the photo's colour balance (dividing by gold per channel would turn it blue).
    const float strongest = std::max({m.colours.metal.x, m.colours.metal.y, m.colours.metal.z});
    m.scale = glm::vec3(kMetalReflectance / strongest);
  }
  return m;
}

// The texture, and with --exr and --preview its linear copy and the preview, made in memory first and written
// only then; a failed write removes what this run already wrote, so a bad destination never leaves a texture
// without its EXR or preview. `decomposition` is the decomposed photo; `photo` is needed for the preview only.
Status write_outputs(const std::string& command, const MakieOptions& o, const ImageRgbaF& photo,
                     const ImageRgbaF& decomposition, const MakieBasis& basis, glm::vec3 scale, ThreadPool& pool,
                     Progress& progress) {
  struct Output {
    std::string path;
    std::function<Status(const std::filesystem::path&)> write;
  };
  const ImageRgba8 texture = makie_texture(decomposition, scale, pool);
  std::vector<Output> outputs{{o.out, [&](const std::filesystem::path& at) { return write_png(at, texture); }}};
  ImageRgbaF texture_linear;
  if (!o.exr.empty()) {
    texture_linear = makie_texture_linear(decomposition, scale, pool);
    outputs.push_back(
        {o.exr, [&](const std::filesystem::path& at) { return write_exr(at, texture_linear, ExrPixelType::Float); }});
  }
  ImageRgba8 preview_picture;
  if (!o.preview.empty()) {
    preview_picture = makie_preview(photo, decomposition, basis, scale);
    outputs.push_back({o.preview, [&](const std::filesystem::path& at) { return write_png(at, preview_picture); }});
  }
  progress.advance(15);
  AtomicFileSet files;  // the texture, its EXR and its preview: all or nothing
  for (const Output& output : outputs) {
    if (Status s = files.write(output.path, output.write); !s) return error_at(command, s.error().message);
    progress.advance(40 / outputs.size());
  }
  if (Status s = files.commit(); !s) return error_at(command, s.error().message);
  return {};
}

// The one line on stderr: the colours used, the basis's condition, the metal's share, the cone, the times.
void report(const std::string& command, const MakieOptions& o, const MakieColours& colours, const MakieBasis& basis,
            const ImageRgbaF& decomposition, double decompose_ms, std::chrono::steady_clock::time_point start,
            unsigned threads) {
  std::string used;
  auto append = [&](const std::string& name, glm::vec3 c) {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "%s%s=%.4g,%.4g,%.4g", used.empty() ? "" : " ", name.c_str(), c.x, c.y, c.z);
    used += buffer;
  };
  // Appended, not "c" + to_string(…): GCC 12 warns falsely (-Wrestrict, its bug 105329) on a literal + string.
  for (std::size_t l = 0; l < colours.urushi.size(); ++l) {
    std::string name = "c";
    name += std::to_string(l + 1);
    append(name, colours.urushi[l]);
  }
  append("m", colours.metal);
  std::string cone;
  for (int l : basis.outside_cone) {
    cone += cone.empty() ? "" : ",";
    cone += std::to_string(l + 1);
  }
  if (!cone.empty()) cone = " metal outside the urushi cone (m'<=0 for c" + cone + ": left out of Eq. 4)";
  const double total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr,
               "%s: wrote %s (%dx%d, %s, condition %.3g, metal on %.1f%% of texels,%s decomposition %.1f ms, "
               "total %.0f ms, %u threads)\n",
               command.c_str(), o.out.c_str(), decomposition.width(), decomposition.height(), used.c_str(),
               basis.condition, 100.0 * metal_share(decomposition), cone.empty() ? "" : (cone + ",").c_str(),
               decompose_ms, total_ms, threads);
}

}  // namespace

int run_makie(const std::vector<std::string>& argv) {
  const std::string command = "urushi makie";
  if (asks_for_help(argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  auto options = read_makie_options(command, argv);
  if (!options) return fail(options.error());
  const MakieOptions& o = *options;

  // Stages weighted by rough cost; reading and writing files dominate big photos.
  Progress progress("makie", 100);
  auto photo = read_linear_photo(o.photo, o.transfer, o.max_pixels);
  if (!photo) return fail(error_at(command + ": --photo", photo.error().message));
  // The photo is in memory; what the decomposition and the outputs add is judged before they are made.
  if (Status s = check_output_memory(command, photo->width(), photo->height(), kMakieBytesPerPixel, o.memory_budget_mb);
      !s)
    return fail(s.error());
  progress.advance(30);
  auto measured = measure_colours(command, o, *photo);
  if (!measured) return fail(measured.error());
  auto basis = make_makie_basis(measured->colours, o.max_condition, command);
  if (!basis) return fail(basis.error());
  progress.advance(5);

  ThreadPool pool(static_cast<unsigned>(o.threads));
  const auto decompose_start = std::chrono::steady_clock::now();
  // In place unless the preview still needs the photo.
  ImageRgbaF kept_photo;
  if (!o.preview.empty()) kept_photo = *photo;
  ImageRgbaF& decomposition = *photo;
  decompose_makie(decomposition, *basis, decomposition, pool);
  const double decompose_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - decompose_start).count();
  progress.advance(10);
  if (Status s = write_outputs(command, o, kept_photo, decomposition, *basis, measured->scale, pool, progress); !s)
    return fail(s.error());
  report(command, o, measured->colours, *basis, decomposition, decompose_ms, start, pool.size());
  return 0;
}

}  // namespace urushi::cli
