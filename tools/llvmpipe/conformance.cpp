// urushi-conformance: renders every conformance scene (scenes.h) with every filter through urushi's
// rasterizer and through Mesa's llvmpipe from the same VertexArrays and DrawState, and reports how closely
// the pictures agree against the project's goals (nearest and bilinear: 99.5 % of covered pixels within
// 1/255; trilinear: 99 % within 2/255; never a coverage mismatch away from a silhouette; every probe right).
// It writes NAME-FILTER-{urushi,llvmpipe,diff}.png and report.md into --out, prints the table, and exits
// non-zero when a goal fails. With --update-goldens DIR it also stores llvmpipe's pictures as
// DIR/NAME-FILTER.png, the golden images urushi's tests compare against without Mesa.
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/thread_pool.h"
#include "core/image/compare.h"
#include "core/image/image_io.h"
#include "core/raster/framebuffer.h"
#include "core/raster/rasterizer.h"
#include "kiosk/common/args.h"
#include "tools/llvmpipe/conformance_report.h"
#include "tools/llvmpipe/gl_reference.h"
#include "tools/llvmpipe/scenes.h"

namespace urushi::conformance {
namespace {

constexpr const char* kUsage =
    "usage: urushi-conformance --out DIR [--update-goldens DIR] [--scene NAME] [--threads N]\n"
    "                          [--depth-bits 0|24|32]\n"
    "\n"
    "Renders the conformance scenes through urushi and through Mesa's llvmpipe (OSMesa) and compares them.\n"
    "  --out DIR             where the pictures and report.md go (created)\n"
    "  --update-goldens DIR  also write llvmpipe's pictures there as golden PNGs (NAME-FILTER.png)\n"
    "  --scene NAME          only this scene\n"
    "  --threads N           urushi's threads, 0 = one per core (default 0; the picture does not depend on "
    "it)\n"
    "  --depth-bits 0|24|32  llvmpipe's depth buffer (default 24; 0: none)\n";

int fail(const std::string& message) {
  std::fprintf(stderr, "urushi-conformance: %s\n", message.c_str());
  return 1;
}

ImageRgba8 render_urushi(Rasterizer& rasterizer, const std::vector<SceneDraw>& draws, int width, int height,
                         const RgbaF& clear, int samples) {
  Framebuffer fb(width, height, Framebuffer::Format::kRgba8, samples);
  fb.clear_colour(clear);
  fb.clear_depth(1.0f);
  for (const SceneDraw& draw : draws) rasterizer.draw(draw.arrays, draw.state, fb);
  return fb.to_image();
}

Result<ImageRgba8> render_llvmpipe(llvmpipe::GlReference& gl, const std::vector<SceneDraw>& draws, const RgbaF& clear,
                                   int samples) {
  std::vector<VertexArrays> vertices;
  std::vector<DrawState> states;
  for (const SceneDraw& draw : draws) {
    vertices.push_back(draw.arrays);
    states.push_back(draw.state);
  }
  if (Status s = gl.draw_sequence(vertices, states, clear, samples); !s) return s.error();
  return gl.read_image();
}

struct Options {
  std::filesystem::path out, goldens;
  std::string only;
  int threads = 0;
  int depth_bits = 24;
};

Result<Options> read_options(int argc, char** argv) {
  std::vector<std::string> words(argv + 1, argv + argc);
  auto args = cli::Args::parse("urushi-conformance", words, {"out", "update-goldens", "scene", "threads", "depth-bits"},
                               {"help"});
  if (!args) return args.error();
  if (args->flag("help")) return Error{""};
  Options o;
  if (auto v = args->text("out"))
    o.out = *v;
  else
    return Error{"urushi-conformance: --out DIR is required"};
  if (auto v = args->text("update-goldens")) o.goldens = *v;
  if (auto v = args->text("scene")) o.only = *v;
  auto threads = args->integer("threads", 0, 0, 256);
  auto depth = args->integer("depth-bits", 24, 0, 32);
  if (!threads) return threads.error();
  if (!depth) return depth.error();
  if (*depth != 0 && *depth != 24 && *depth != 32) return args->error("depth-bits", "must be 0, 24 or 32");
  o.threads = *threads;
  o.depth_bits = *depth;
  return o;
}

Status write_pictures(const Options& o, const std::string& base, const ImageRgba8& picture_u,
                      const ImageRgba8& picture_l, int tolerance) {
  if (Status s = write_image(o.out / (base + "-urushi.png"), picture_u); !s) return s;
  if (Status s = write_image(o.out / (base + "-llvmpipe.png"), picture_l); !s) return s;
  if (Status s = write_image(o.out / (base + "-diff.png"), diff_image(picture_u, picture_l, tolerance)); !s) return s;
  if (!o.goldens.empty()) return write_image(o.goldens / (base + ".png"), picture_l);
  return {};
}

// One scene: its coverage once, then its colour with each filter; appends a Comparison per filter.
Status run_scene(const ConformanceScene& scene, const Options& o, llvmpipe::GlReference& gl, Rasterizer& rasterizer,
                 std::vector<Comparison>& results) {
  SceneSetup setup;
  if (Status s = scene.build(setup); !s) return s;
  if (Status s = gl.resize(setup.width, setup.height); !s) return s;

  const CoverageDraw coverage = coverage_draw(setup);
  const ImageRgba8 coverage_u =
      render_urushi(rasterizer, coverage.draws, setup.width, setup.height, kCoverageClear, setup.samples);
  auto coverage_l = render_llvmpipe(gl, coverage.draws, kCoverageClear, setup.samples);
  if (!coverage_l) return coverage_l.error();

  std::vector<Filter> filters(std::begin(kFilters), std::end(kFilters));
  if (!setup.textured()) filters.resize(1);
  bool coverage_differs = false;
  for (Filter filter : filters) {
    setup.set_filter(filter);
    const std::string label = setup.textured() ? filter_name(filter) : "flat";
    const std::vector<SceneDraw> draws = setup.draws();
    const ImageRgba8 colour_u = render_urushi(rasterizer, draws, setup.width, setup.height, setup.clear, setup.samples);
    auto colour_l = render_llvmpipe(gl, draws, setup.clear, setup.samples);
    if (!colour_l) return colour_l.error();

    Comparison result = compare_renders(colour_u, *colour_l, coverage_u, *coverage_l);
    result.scene = scene.name;
    result.filter = label;
    check_probes(scene.probes, colour_u, "urushi", result);
    check_probes(scene.probes, *colour_l, "llvmpipe", result);
    coverage_differs = result.coverage_silhouette + result.coverage_interior > 0;

    const ImageRgba8 picture_u = opaque(colour_u), picture_l = opaque(*colour_l);
    const int tolerance = filter == Filter::kLinearMipmapLinear ? 2 : 1;
    std::printf("%-18s %-9s %s\n", scene.name.c_str(), label.c_str(),
                compare(picture_u, picture_l, tolerance).summary().c_str());
    if (Status s = write_pictures(o, scene.name + "-" + label, picture_u, picture_l, tolerance); !s) return s;
    results.push_back(std::move(result));
  }
  if (coverage_differs)
    return write_image(o.out / (scene.name + "-coverage-diff.png"), diff_image(coverage_u, *coverage_l, 0));
  return {};
}

int run(int argc, char** argv) {
  auto options = read_options(argc, argv);
  if (!options) {
    if (options.error().message.empty()) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    std::fprintf(stderr, "%s\n%s", options.error().message.c_str(), kUsage);
    return 2;
  }
  const Options& o = *options;
  for (const std::filesystem::path& dir : {o.out, o.goldens}) {
    std::error_code ec;
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    if (ec) return fail(dir.string() + ": " + ec.message());
  }

  auto gl = llvmpipe::GlReference::create(64, 64, o.depth_bits);
  if (!gl) return fail(gl.error().message);
  const std::string renderer = (*gl)->renderer();
  std::printf("reference: %s, %d-bit depth\n", renderer.c_str(), o.depth_bits);
  ThreadPool pool(static_cast<unsigned>(o.threads));
  Rasterizer rasterizer(pool);

  std::vector<Comparison> results;
  bool found = false;
  for (const ConformanceScene& scene : conformance_scenes()) {
    if (!o.only.empty() && scene.name != o.only) continue;
    found = true;
    Status s = run_scene(scene, o, **gl, rasterizer, results);
    (*gl)->forget_textures();  // the scene's Textures are gone
    if (!s) return fail(scene.name + ": " + s.error().message);
  }
  if (!found) return fail("no scene named '" + o.only + "'");

  const std::string table = markdown_table(results);
  const std::string report = "# urushi vs llvmpipe conformance\n\nReference: " + renderer + ", " +
                             std::to_string(o.depth_bits) + "-bit depth.\n\n" + table + "\n" +
                             markdown_details(results);
  if (Status s = write_file_atomically(o.out / "report.md", std::as_bytes(std::span(report))); !s)
    return fail(s.error().message);
  std::printf("\n%s\nwrote %s\n", table.c_str(), (o.out / "report.md").string().c_str());

  int failed = 0;
  for (const Comparison& r : results) failed += !r.passed();
  if (failed)
    std::printf("%d of %zu goals FAILED\n", failed, results.size());
  else
    std::printf("all %zu goals met\n", results.size());
  return failed ? 1 : 0;
}

}  // namespace
}  // namespace urushi::conformance

int main(int argc, char** argv) {
  return urushi::conformance::run(argc, argv);
}
