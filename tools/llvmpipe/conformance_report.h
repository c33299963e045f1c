// The numbers urushi-conformance reports for one scene and filter, and the markdown they are printed as.
//
// Colour is compared on RGB (alpha, the makie pass's metal coverage, is reported separately) over the pixels
// that either renderer covers, so that an empty background cannot inflate the share of matching pixels.
// Coverage comes from a separate flat-white render of the same draw on black. A pixel is on the silhouette
// when any of its 8 neighbours is background in llvmpipe's coverage (neighbours outside the picture are not
// background), otherwise it is interior: a coverage mismatch on the silhouette is a tie or rounding decision
// on an edge, one in the interior is a hole or a stray fragment, which the goals do not allow.
#pragma once

#include <string>
#include <vector>

#include "core/image/image.h"
#include "core/raster/state.h"
#include "tools/llvmpipe/scenes.h"

namespace urushi::conformance {

struct PixelSample {
  int x = 0, y = 0;  // y = 0 the top row (GL window row = height − 1 − y)
  Rgba8 urushi, llvmpipe;
  int diff = 0;  // largest RGB difference
};

struct Comparison {
  std::string scene;
  std::string filter;  // "nearest", "bilinear", "trilinear", or "flat" for an untextured scene
  int width = 0, height = 0;
  long covered = 0;              // pixels covered by either renderer
  long exact = 0;                // of those, identical RGB
  long within1 = 0;              //           largest RGB difference <= 1
  long within2 = 0;              //                                 <= 2
  int max_diff = 0;              // largest RGB difference over covered pixels
  int max_interior = 0;          // the same over covered pixels away from llvmpipe's silhouette
  int max_alpha = 0;             // largest alpha difference anywhere
  long coverage_silhouette = 0;  // pixels one renderer covers and the other does not
  long coverage_interior = 0;
  long probes_failed = 0;                        // scene probes that did not hold in one picture or the other
  std::vector<PixelSample> worst;                // largest colour differences, worst first
  std::vector<PixelSample> coverage_mismatches;  // a few, interior ones first
  std::vector<std::string> probe_messages;

  double percent_exact() const { return covered ? 100.0 * static_cast<double>(exact) / covered : 100.0; }
  double percent_within1() const { return covered ? 100.0 * static_cast<double>(within1) / covered : 100.0; }
  double percent_within2() const { return covered ? 100.0 * static_cast<double>(within2) / covered : 100.0; }
  // The goal for this filter, e.g. ">= 99.5% within 1", and whether it is met (with no interior coverage
  // mismatch and every probe right).
  std::string goal() const;
  bool passed() const;
};

// `colour_*` are the shaded pictures, `coverage_*` the flat renders (white on kCoverageClear), all top-down.
Comparison compare_renders(const ImageRgba8& colour_urushi, const ImageRgba8& colour_llvmpipe,
                           const ImageRgba8& coverage_urushi, const ImageRgba8& coverage_llvmpipe);

// Appends a message per probe that does not hold in `picture` (named `renderer`).
void check_probes(const std::vector<Probe>& probes, const ImageRgba8& picture, const std::string& renderer,
                  Comparison& result);

// The summary table, and the detail (worst pixels, coverage mismatches, probes) per failing or imperfect row.
std::string markdown_table(const std::vector<Comparison>& results);
std::string markdown_details(const std::vector<Comparison>& results);

}  // namespace urushi::conformance
