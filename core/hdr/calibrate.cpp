#include "core/hdr/calibrate.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "core/hdr/merge.h"

namespace urushi {
namespace {

constexpr int kStrata = 16;
constexpr int kCells = 8;   // the frame is split kCells × kCells for spreading a stratum's samples
constexpr int kWindow = 2;  // the smoothness window is (2·kWindow + 1)² pixels
constexpr int kCandidatesPerSample = 16;

struct Candidate {
  std::size_t pixel;
  double brightness;  // rough ln radiance
  int spread;         // largest code range in the window, over channels
  int cell;
};

// Cholesky factorisation and solve of the dense symmetric positive definite system S x = b, in place.
// False when S is not positive definite: the bracket does not determine g.
bool cholesky_solve(std::vector<double>& s, std::vector<double>& b, int n) {
  double largest = 0;
  for (int i = 0; i < n; ++i) largest = std::max(largest, s[i * n + i]);
  for (int j = 0; j < n; ++j) {
    double* row_j = &s[j * n];
    double d = row_j[j];
    for (int k = 0; k < j; ++k) d -= row_j[k] * row_j[k];
    if (!(d > 1e-13 * largest)) return false;
    d = std::sqrt(d);
    row_j[j] = d;
    for (int i = j + 1; i < n; ++i) {
      double* row_i = &s[i * n];
      double v = row_i[j];
      for (int k = 0; k < j; ++k) v -= row_i[k] * row_j[k];
      row_i[j] = v / d;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = b
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= s[i * n + k] * b[k];
    b[i] = v / s[i * n + i];
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ x = y
    double v = b[i];
    for (int k = i + 1; k < n; ++k) v -= s[k * n + i] * b[k];
    b[i] = v / s[i * n + i];
  }
  return true;
}

// The sample count OpenCV's CalibrateDebevec uses by default, with λ = 10: the balance λ is defined against.
constexpr double kDebevecSamples = 70;

// g for one channel; empty when the system is singular.
std::vector<double> solve_channel(const Bracket& br, const std::vector<std::size_t>& samples, int channel,
                                  double lambda) {
  const int n = br.levels;
  const int mid = n / 2;
  std::vector<double> s(static_cast<std::size_t>(n) * n, 0.0), rhs(n, 0.0);
  std::vector<double> log_dt(br.shots());
  for (std::size_t j = 0; j < br.shots(); ++j) log_dt[j] = std::log(br.exposures[j]);

  // Smoothness rows λ w(z) (g(z−1) − 2g(z) + g(z+1)), weighted by N/70 for N samples: the data rows grow with
  // the sample count while the smoothness rows do not, so a fixed λ would smooth less the more pixels are used
  // (measured on fixtures/makie: λ = 10 gave 0.026 stops RMS at 70 samples but 0.037 at 1000 and 0.041 at
  // 2000). Scaled, λ keeps the meaning it has in Debevec & Malik's and OpenCV's 70-sample default.
  const double per_sample = static_cast<double>(samples.size()) / kDebevecSamples;
  for (int z = 1; z + 1 < n; ++z) {
    const double k = lambda * hat_weight(z, n);
    const double k2 = k * k * per_sample;
    const int at[3] = {z - 1, z, z + 1};
    const double c[3] = {1, -2, 1};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s[at[a] * n + at[b]] += k2 * c[a] * c[b];
  }
  // Data rows w (g(z_ij) − ln E_i − ln Δt_j), ln E_i eliminated: S −= b_i b_iᵀ / D_i, rhs −= b_i r_i / D_i,
  // where b_i[z] = −Σ_j w² over shots showing z, D_i = Σ_j w², r_i = −Σ_j w² ln Δt_j.
  std::vector<int> codes(br.shots());
  std::vector<double> weights(br.shots());
  for (std::size_t pixel : samples) {
    double d = 0, r = 0;
    int used = 0;
    for (std::size_t j = 0; j < br.shots(); ++j) {
      codes[j] = br.codes[j][pixel * 3 + channel];
      const double w = hat_weight(codes[j], n);
      weights[j] = w * w;
      if (w > 0) ++used;
      d += weights[j];
      r -= weights[j] * log_dt[j];
      s[codes[j] * n + codes[j]] += weights[j];
      rhs[codes[j]] += weights[j] * log_dt[j];
    }
    if (used == 0) continue;
    for (std::size_t a = 0; a < br.shots(); ++a) {
      if (weights[a] == 0) continue;
      rhs[codes[a]] -= -weights[a] * r / d;
      for (std::size_t b = 0; b < br.shots(); ++b)
        if (weights[b] != 0) s[codes[a] * n + codes[b]] -= weights[a] * weights[b] / d;
    }
  }
  // g(mid) = 0: its row and column become the identity, which is elimination since g(mid) multiplies nothing.
  for (int z = 0; z < n; ++z) s[mid * n + z] = s[z * n + mid] = 0;
  s[mid * n + mid] = 1;
  rhs[mid] = 0;
  if (!cholesky_solve(s, rhs, n)) return {};
  // Physics makes g non-decreasing; where weights are tiny (near the clipped ends) noise can make the solution dip,
  // so it is made monotone outward from the middle, where it is best determined.
  for (int z = mid + 1; z < n; ++z) rhs[z] = std::max(rhs[z], rhs[z - 1]);
  for (int z = mid - 1; z >= 0; --z) rhs[z] = std::min(rhs[z], rhs[z + 1]);
  return rhs;
}

}  // namespace

std::vector<std::size_t> select_samples(const Bracket& br, int count) {
  if (count <= 0) return {};
  const int w = br.width, h = br.height, n = br.levels;
  const double candidates_wanted = static_cast<double>(count) * kCandidatesPerSample;
  const int stride = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(br.pixels()) / candidates_wanted)));
  const int margin = std::min({kWindow, (w - 1) / 2, (h - 1) / 2});
  const double mid = 0.5 * (n - 1);

  std::vector<Candidate> all;
  for (int y = margin; y < h - margin; y += stride) {
    for (int x = margin; x < w - margin; x += stride) {
      const std::size_t pixel = static_cast<std::size_t>(y) * w + x;
      // The shot where the pixel's mean code is nearest mid-grey, and whether any shot shows it unclipped.
      std::size_t best = 0;
      double best_distance = 1e300, best_mean = 0;
      bool usable = false;
      for (std::size_t j = 0; j < br.shots(); ++j) {
        const std::uint16_t* c = &br.codes[j][pixel * 3];
        const double mean = (c[0] + c[1] + c[2]) / 3.0;
        usable |= hat_weight(c[0], n) > 0 || hat_weight(c[1], n) > 0 || hat_weight(c[2], n) > 0;
        if (std::abs(mean - mid) < best_distance) {
          best_distance = std::abs(mean - mid);
          best = j;
          best_mean = mean;
        }
      }
      if (!usable) continue;
      int spread = 0;
      for (int c = 0; c < 3; ++c) {
        int lo = n, hi = -1;
        for (int dy = -margin; dy <= margin; ++dy)
          for (int dx = -margin; dx <= margin; ++dx) {
            const int z = br.codes[best][((static_cast<std::size_t>(y + dy)) * w + (x + dx)) * 3 + c];
            lo = std::min(lo, z);
            hi = std::max(hi, z);
          }
        spread = std::max(spread, hi - lo);
      }
      const double brightness = std::log((best_mean + 0.5) / n) - std::log(br.exposures[best]);
      const int cell = std::min(kCells - 1, y * kCells / h) * kCells + std::min(kCells - 1, x * kCells / w);
      all.push_back({pixel, brightness, spread, cell});
    }
  }
  if (all.empty()) return {};
  const auto [lo_it, hi_it] = std::minmax_element(
      all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.brightness < b.brightness; });
  const double lo = lo_it->brightness, range = std::max(hi_it->brightness - lo, 1e-9);
  std::vector<std::vector<Candidate>> strata(kStrata);
  for (const Candidate& c : all)
    strata[std::min(kStrata - 1, static_cast<int>((c.brightness - lo) / range * kStrata))].push_back(c);

  std::vector<std::size_t> chosen;
  int strata_left = kStrata;
  for (auto& stratum : strata) {
    // A stratum with too few candidates passes its unused share on to the brighter ones.
    const std::size_t quota = (static_cast<std::size_t>(count) - chosen.size()) / strata_left--;
    if (stratum.empty() || quota == 0) continue;
    std::sort(stratum.begin(), stratum.end(), [](const Candidate& a, const Candidate& b) {
      return std::tie(a.spread, a.pixel) < std::tie(b.spread, b.pixel);
    });
    stratum.resize(std::max<std::size_t>(std::min(quota, stratum.size()), (stratum.size() + 1) / 2));
    // Round-robin over the cells, smoothest first within each, so the stratum's samples cover the frame.
    std::vector<std::vector<std::size_t>> cells(kCells * kCells);
    for (const Candidate& c : stratum) cells[c.cell].push_back(c.pixel);
    std::size_t taken = 0;
    for (std::size_t round = 0; taken < quota && taken < stratum.size(); ++round)
      for (const auto& cell : cells)
        if (round < cell.size() && taken < quota) {
          chosen.push_back(cell[round]);
          ++taken;
        }
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

Result<Calibration> calibrate_response(const Bracket& bracket, const CalibrationOptions& options, ThreadPool& pool) {
  if (Status s = validate_bracket(bracket); !s) return s.error();
  if (!(options.lambda >= 0) || !std::isfinite(options.lambda))
    return error_at(bracket.source, "smoothness lambda must be a number >= 0");
  if (options.neutral)
    if (Status s = check_rect(bracket.source + ": neutral", *options.neutral, bracket.width, bracket.height); !s)
      return s.error();
  Calibration result;
  const std::vector<std::size_t> samples = select_samples(bracket, options.samples);
  result.samples = samples.size();
  result.response.levels = bracket.levels;
  pool.parallel_for(3, [&](std::size_t c, unsigned) {
    result.response.g[c] = solve_channel(bracket, samples, static_cast<int>(c), options.lambda);
  });
  constexpr const char* kName[3] = {"red", "green", "blue"};
  for (int c = 0; c < 3; ++c)
    if (result.response.g[c].empty())
      return error_at(bracket.source, std::string("the ") + kName[c] +
                                          " response is not determined: too few pixels seen unclipped in two or more "
                                          "shots (a bracket of more overlapping exposures, or more --samples)");
  if (options.neutral) {
    const std::array<double, 3> card = mean_log_radiance(bracket, result.response, *options.neutral);
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(card[c]))
        return error_at(bracket.source, std::string("neutral rectangle: every ") + kName[c] +
                                            " code there is clipped or black in all shots");
    for (int c : {0, 2})
      for (double& v : result.response.g[c]) v += card[1] - card[c];
    const FrameRect& r = *options.neutral;
    result.response.balance = "neutral rectangle " + std::to_string(r.x) + "," + std::to_string(r.y) + "," +
                              std::to_string(r.width) + "," + std::to_string(r.height) + " made R=G=B";
  }
  // Float precision, the file's: a response used straight away and one read back from its file merge alike.
  for (auto& g : result.response.g)
    for (double& v : g) v = static_cast<float>(v);
  if (Status s = validate_response(bracket.source, result.response); !s) return s.error();
  return result;
}

}  // namespace urushi
