#include "core/room/median_cut.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace urushi {
namespace {

constexpr double kPi = std::numbers::pi;

struct Region {
  int x0, y0, x1, y1;  // texels [x0, x1) × [y0, y1)
  double power;
};

// A summed-area table of luminance × solid angle, (w + 1) × (h + 1).
class PowerTable {
 public:
  explicit PowerTable(const ImageRgbaF& p) : w_(p.width()), h_(p.height()), sum_((w_ + 1) * (h_ + 1), 0.0) {
    for (int y = 0; y < h_; ++y) {
      const double omega = 2.0 * kPi / w_ * (std::cos(kPi * y / h_) - std::cos(kPi * (y + 1) / h_));
      double row = 0.0;
      for (int x = 0; x < w_; ++x) {
        const RgbaF& c = p.at(x, y);
        row += (0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b) * omega;
        at(x + 1, y + 1) = at(x + 1, y) + row;
      }
    }
  }
  double power(int x0, int y0, int x1, int y1) const { return at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0); }

 private:
  double& at(int x, int y) { return sum_[static_cast<std::size_t>(y) * (w_ + 1) + x]; }
  double at(int x, int y) const { return sum_[static_cast<std::size_t>(y) * (w_ + 1) + x]; }
  int w_, h_;
  std::vector<double> sum_;
};

// Cuts r in two where its power halves; false if it is one texel.
bool cut(const PowerTable& t, const Region& r, int h, Region& a, Region& b) {
  const double theta_mid = kPi * 0.5 * (r.y0 + r.y1) / h;
  const double width = (r.x1 - r.x0) * std::sin(theta_mid), height = r.y1 - r.y0;
  const bool across_x = r.x1 - r.x0 > 1 && (width >= height || r.y1 - r.y0 <= 1);
  if (!across_x && r.y1 - r.y0 <= 1) return false;
  const int lo = across_x ? r.x0 : r.y0, hi = across_x ? r.x1 : r.y1;
  int best = lo + 1;
  double best_gap = 1e300;
  for (int s = lo + 1; s < hi; ++s) {
    const double first = across_x ? t.power(r.x0, r.y0, s, r.y1) : t.power(r.x0, r.y0, r.x1, s);
    const double gap = std::abs(2.0 * first - r.power);
    if (gap < best_gap) best_gap = gap, best = s;
  }
  a = r;
  b = r;
  if (across_x)
    a.x1 = b.x0 = best;
  else
    a.y1 = b.y0 = best;
  a.power = t.power(a.x0, a.y0, a.x1, a.y1);
  b.power = t.power(b.x0, b.y0, b.x1, b.y1);
  return true;
}

}  // namespace

std::vector<DistantLight> median_cut(const EnvironmentMap& map, int count) {
  const ImageRgbaF& p = map.picture();
  const int w = p.width(), h = p.height();
  const PowerTable table(p);
  std::vector<Region> regions = {{0, 0, w, h, table.power(0, 0, w, h)}};
  while (static_cast<int>(regions.size()) < count) {
    // The region of most power is cut next; ties go to the first, so the cut is the same on every machine.
    std::size_t pick = regions.size();
    for (std::size_t i = 0; i < regions.size(); ++i) {
      const Region& r = regions[i];
      if (r.x1 - r.x0 <= 1 && r.y1 - r.y0 <= 1) continue;
      if (pick == regions.size() || r.power > regions[pick].power) pick = i;
    }
    if (pick == regions.size()) break;
    Region a, b;
    if (!cut(table, regions[pick], h, a, b)) break;
    regions[pick] = a;
    regions.push_back(b);
  }
  std::vector<DistantLight> lights;
  for (const Region& r : regions) {
    glm::dvec3 rgb(0.0), towards(0.0);
    for (int y = r.y0; y < r.y1; ++y) {
      const double omega = 2.0 * kPi / w * (std::cos(kPi * y / h) - std::cos(kPi * (y + 1) / h));
      for (int x = r.x0; x < r.x1; ++x) {
        const RgbaF& c = p.at(x, y);
        const glm::dvec3 e = glm::dvec3(c.r, c.g, c.b) * omega;
        rgb += e;
        const glm::vec3 d = EnvironmentMap::direction_of((static_cast<float>(x) + 0.5f) / static_cast<float>(w),
                                                         (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
        towards += glm::dvec3(d) * (0.2126 * e.r + 0.7152 * e.g + 0.0722 * e.b + 1e-30);
      }
    }
    if (!(rgb.r + rgb.g + rgb.b > 0.0)) continue;
    DistantLight l;
    l.direction = map.to_room(glm::normalize(glm::vec3(towards)));
    l.irradiance = glm::vec3(rgb) * map.intensity();
    lights.push_back(l);
  }
  return lights;
}

}  // namespace urushi
