#include "tools/synth/camera.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/base/atomic_file.h"
#include "core/base/thread_pool.h"
#include "core/image/png.h"
#include "tools/synth/random.h"

namespace urushi::synth {
namespace {

// a and the toe's slope from value and slope continuity at x = toe: with r = 1/gamma and t = toe^r,
// (1 + a) t - a = slope * toe and (1 + a) r t / toe = slope give a = t (1 - r) / (1 - t (1 - r)).
struct ToeConstants {
  double a, slope;
};
ToeConstants toe_constants(const ChannelResponse& c) {
  const double r = 1.0 / c.gamma;
  const double t = std::pow(c.toe, r);
  const double a = t * (1.0 - r) / (1.0 - t * (1.0 - r));
  return {a, (1.0 + a) * r * t / c.toe};
}

std::string response_line(int code, double r, double g, double b) {
  char line[128];
  std::snprintf(line, sizeof line, "%d %.9g %.9g %.9g\n", code, r, g, b);
  return line;
}

// Stream numbers of the two noise sources, per shot and channel.
std::uint64_t noise_stream(std::uint64_t shot, int channel, int source) {
  return (shot * 3 + static_cast<std::uint64_t>(channel)) * 2 + static_cast<std::uint64_t>(source);
}

template <class Image, class Store>
Image shoot(const CameraModel& camera, const ImageRgbaF& radiance, double exposure_s, std::uint64_t seed,
            std::uint64_t shot, unsigned threads, int levels, Store store) {
  Image out(radiance.width(), radiance.height());
  ThreadPool pool(threads);
  const int width = radiance.width();
  pool.parallel_for(static_cast<std::size_t>(radiance.height()), [&](std::size_t row, unsigned) {
    const int y = static_cast<int>(row);
    for (int x = 0; x < width; ++x) {
      const RgbaF& e = radiance.at(x, y);
      const float channels[3] = {e.r, e.g, e.b};
      const std::uint64_t pixel =
          static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(width) + static_cast<std::uint64_t>(x);
      double codes[3];
      for (int c = 0; c < 3; ++c) {
        const double relative = std::max(0.0, double(channels[c]) * exposure_s / camera.saturation_exposure[c]);
        double electrons = relative * camera.full_well;
        if (camera.noise) {
          // Photon arrivals are Poisson; at the tens of electrons and more that matter here, normal with
          // variance = mean is indistinguishable from it.
          electrons += std::sqrt(electrons) * standard_normal(random_key(seed, noise_stream(shot, c, 0), pixel));
          electrons += camera.read_noise * standard_normal(random_key(seed, noise_stream(shot, c, 1), pixel));
        }
        const double clipped = std::clamp(electrons / camera.full_well, 0.0, 1.0);
        codes[c] = std::round(camera.response[c].signal(clipped) * (levels - 1));
      }
      store(out.at(x, y), codes);
    }
  });
  return out;
}

}  // namespace

double ChannelResponse::signal(double x) const {
  const ToeConstants k = toe_constants(*this);
  x = std::clamp(x, 0.0, 1.0);
  const double y = x < toe ? x * k.slope : (1.0 + k.a) * std::pow(x, 1.0 / gamma) - k.a;
  return (1.0 + shoulder) * y / (y + shoulder);
}

double ChannelResponse::exposure(double v) const {
  const ToeConstants k = toe_constants(*this);
  v = std::clamp(v, 0.0, 1.0);
  const double y = shoulder * v / (1.0 + shoulder - v);
  const double toe_signal = toe * k.slope;
  return y < toe_signal ? y / k.slope : std::pow((y + k.a) / (1.0 + k.a), gamma);
}

double CameraModel::expected_code(int channel, double sensor_exposure, int levels) const {
  assert(channel >= 0 && channel < 3);
  const double relative = std::clamp(sensor_exposure / saturation_exposure[channel], 0.0, 1.0);
  return response[channel].signal(relative) * (levels - 1);
}

std::array<std::vector<double>, 3> CameraModel::true_log_response(int levels) const {
  std::array<std::vector<double>, 3> g;
  const double top = levels - 1;
  for (int c = 0; c < 3; ++c) {
    g[c].resize(static_cast<std::size_t>(levels));
    for (int z = 0; z < levels; ++z) {
      const double code = std::clamp(static_cast<double>(z), 0.5, top - 0.5);
      g[c][z] = std::log(saturation_exposure[c] * response[c].exposure(code / top));
    }
  }
  return g;
}

ImageRgba8 shoot8(const CameraModel& camera, const ImageRgbaF& radiance, double exposure_s, std::uint64_t seed,
                  std::uint64_t shot, unsigned threads) {
  return shoot<ImageRgba8>(camera, radiance, exposure_s, seed, shot, threads, 256, [](Rgba8& p, const double* c) {
    p = {std::uint8_t(c[0]), std::uint8_t(c[1]), std::uint8_t(c[2]), 255};
  });
}

ImageRgba16 shoot16(const CameraModel& camera, const ImageRgbaF& radiance, double exposure_s, std::uint64_t seed,
                    std::uint64_t shot, unsigned threads) {
  return shoot<ImageRgba16>(camera, radiance, exposure_s, seed, shot, threads, 65536, [](Rgba16& p, const double* c) {
    p = {std::uint16_t(c[0]), std::uint16_t(c[1]), std::uint16_t(c[2]), 65535};
  });
}

std::vector<double> bracket_exposures(double shortest_s, int count) {
  std::vector<double> exposures;
  for (int k = 0; k < count; ++k) exposures.push_back(std::ldexp(shortest_s, k));
  return exposures;
}

Status write_bracket(const std::filesystem::path& folder, const CameraModel& camera, const ImageRgbaF& radiance,
                     const BracketOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return error_at(folder.string(), "cannot create the folder: " + ec.message());
  nlohmann::ordered_json shots = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < options.exposures_s.size(); ++k) {
    assert(k == 0 || options.exposures_s[k] > options.exposures_s[k - 1]);
    const std::string file = options.prefix + std::to_string(k) + ".png";
    const double t = options.exposures_s[k];
    const Status written =
        options.sixteen_bit ? write_png16(folder / file, shoot16(camera, radiance, t, options.seed, k, options.threads))
                            : write_png(folder / file, shoot8(camera, radiance, t, options.seed, k, options.threads));
    if (!written) return written;
    shots.push_back({{"file", file}, {"exposure_s", t}});
  }
  const nlohmann::ordered_json sidecar = {{"format", "urushi-bracket 1"}, {"shots", shots}};
  const std::string text = sidecar.dump(2) + "\n";
  return write_file_atomically(folder / "bracket.json", std::as_bytes(std::span(text)));
}

std::string format_response_file(const std::array<std::vector<double>, 3>& g) {
  std::string text = "urushi-response 1\nlevels " + std::to_string(g[0].size()) + "\n";
  text += "# code g_red g_green g_blue   (g = ln of the exposure E*dt that gives the code; Debevec-Malik)\n";
  for (std::size_t z = 0; z < g[0].size(); ++z) text += response_line(static_cast<int>(z), g[0][z], g[1][z], g[2][z]);
  return text;
}

}  // namespace urushi::synth
