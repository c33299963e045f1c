// Per-pixel statistics of two renders of one scene and their markdown. See conformance_report.h for what is
// counted over which pixels.
#include "tools/llvmpipe/conformance_report.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace urushi::conformance {
namespace {

constexpr std::size_t kSamples = 8;

bool is_background(const ImageRgba8& coverage, int x, int y) {
  const Rgba8& p = coverage.at(x, y);
  return p.r == 0 && p.g == 0 && p.b == 0;
}

bool on_silhouette(const ImageRgba8& coverage, int x, int y) {
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx == 0 && dy == 0) continue;
      int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= coverage.width() || ny >= coverage.height()) continue;
      if (is_background(coverage, nx, ny)) return true;
    }
  }
  return false;
}

int rgb_diff(const Rgba8& a, const Rgba8& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

std::string rgb(const Rgba8& p) {
  char text[32];
  std::snprintf(text, sizeof text, "(%d, %d, %d)", p.r, p.g, p.b);
  return text;
}

std::string sample_line(const PixelSample& s, int height) {
  char text[160];
  std::snprintf(text, sizeof text, "(%d, %d) [GL window row %d]: urushi %s, llvmpipe %s, diff %d", s.x, s.y,
                height - 1 - s.y, rgb(s.urushi).c_str(), rgb(s.llvmpipe).c_str(), s.diff);
  return text;
}

}  // namespace

std::string Comparison::goal() const {
  return filter == "trilinear" ? ">= 99% within 2" : ">= 99.5% within 1";
}

bool Comparison::passed() const {
  bool colour = filter == "trilinear" ? percent_within2() >= 99.0 : percent_within1() >= 99.5;
  return colour && coverage_interior == 0 && probes_failed == 0;
}

Comparison compare_renders(const ImageRgba8& cu, const ImageRgba8& cl, const ImageRgba8& vu, const ImageRgba8& vl) {
  Comparison r;
  r.width = cl.width();
  r.height = cl.height();
  std::vector<PixelSample> differing, mismatched;
  for (int y = 0; y < r.height; ++y) {
    for (int x = 0; x < r.width; ++x) {
      const Rgba8& a = cu.at(x, y);
      const Rgba8& b = cl.at(x, y);
      r.max_alpha = std::max(r.max_alpha, std::abs(a.a - b.a));
      const bool covered_u = !is_background(vu, x, y), covered_l = !is_background(vl, x, y);
      if (!covered_u && !covered_l) continue;
      const bool silhouette = on_silhouette(vl, x, y);
      const int d = rgb_diff(a, b);
      ++r.covered;
      r.exact += d == 0;
      r.within1 += d <= 1;
      r.within2 += d <= 2;
      r.max_diff = std::max(r.max_diff, d);
      if (!silhouette) r.max_interior = std::max(r.max_interior, d);
      if (d > 1) differing.push_back({x, y, a, b, d});
      if (covered_u != covered_l) {
        (silhouette ? r.coverage_silhouette : r.coverage_interior)++;
        PixelSample s{x, y, vu.at(x, y), vl.at(x, y), silhouette ? 0 : 1};  // diff: 1 marks interior
        mismatched.push_back(s);
      }
    }
  }
  auto worst_first = [](const PixelSample& p, const PixelSample& q) { return p.diff > q.diff; };
  std::size_t n = std::min(kSamples, differing.size());
  std::partial_sort(differing.begin(), differing.begin() + static_cast<std::ptrdiff_t>(n), differing.end(),
                    worst_first);
  r.worst.assign(differing.begin(), differing.begin() + static_cast<std::ptrdiff_t>(n));
  std::stable_sort(mismatched.begin(), mismatched.end(), worst_first);
  mismatched.resize(std::min(kSamples, mismatched.size()));
  r.coverage_mismatches = std::move(mismatched);
  return r;
}

void check_probes(const std::vector<Probe>& probes, const ImageRgba8& picture, const std::string& renderer,
                  Comparison& result) {
  for (const Probe& p : probes) {
    const Rgba8& got = picture.at(p.x, p.y);
    if (rgb_diff(got, p.expected) <= 1) continue;
    ++result.probes_failed;
    result.probe_messages.push_back(renderer + " (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
                                    "): expected " + rgb(p.expected) + ", got " + rgb(got));
  }
}

std::string markdown_table(const std::vector<Comparison>& results) {
  std::string out =
      "| scene | filter | covered px | identical | within 1 | within 2 | max diff | max diff interior | max "
      "alpha diff "
      "| coverage mismatch silhouette | coverage mismatch interior | goal | result |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n";
  for (const Comparison& r : results) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "| %s | %s | %ld | %.3f %% | %.3f %% | %.3f %% | %d | %d | %d | %ld | %ld | %s | %s |\n",
                  r.scene.c_str(), r.filter.c_str(), r.covered, r.percent_exact(), r.percent_within1(),
                  r.percent_within2(), r.max_diff, r.max_interior, r.max_alpha, r.coverage_silhouette,
                  r.coverage_interior, r.goal().c_str(), r.passed() ? "pass" : "**FAIL**");
    out += line;
  }
  return out;
}

std::string markdown_details(const std::vector<Comparison>& results) {
  std::string out;
  for (const Comparison& r : results) {
    if (r.worst.empty() && r.coverage_mismatches.empty() && r.probe_messages.empty()) continue;
    out += "### " + r.scene + " / " + r.filter + "\n\n";
    for (const std::string& m : r.probe_messages) out += "- probe failed: " + m + "\n";
    if (!r.worst.empty()) {
      out += "Largest colour differences (x, y from the top-left):\n\n";
      for (const PixelSample& s : r.worst) out += "- " + sample_line(s, r.height) + "\n";
    }
    if (!r.coverage_mismatches.empty()) {
      out += "\nCoverage mismatches (255 = covered):\n\n";
      for (const PixelSample& s : r.coverage_mismatches) {
        char line[200];
        std::snprintf(line, sizeof line, "- (%d, %d) [GL window row %d], %s: urushi %s, llvmpipe %s\n", s.x, s.y,
                      r.height - 1 - s.y, s.diff ? "interior" : "silhouette", s.urushi.r ? "covered" : "empty",
                      s.llvmpipe.r ? "covered" : "empty");
        out += line;
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace urushi::conformance
