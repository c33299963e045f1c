#include "platform/capture/fixture_camera.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "core/hdr/bracket.h"
#include "core/image/png.h"

namespace urushi::capture {
namespace {

class FixtureCamera final : public Camera {
 public:
  FixtureCamera(CameraInfo info, FixtureOptions options, std::vector<ImageRgba8> shots, std::vector<double> exposures)
      : info_(std::move(info)), options_(options), shots_(std::move(shots)), exposures_(std::move(exposures)) {}

  const CameraInfo& info() const override { return info_; }

  std::vector<FrameFormat> formats() override { return {native()}; }

  std::vector<ControlRange> controls() override {
    return {{"exposure_s", exposures_.front(), exposures_.back(), 0, exposures_[current_]}, {"gain", 1, 1, 0, 1}};
  }

  Status configure(const FrameFormat& format) override {
    if (Status s = present(); !s) return s;
    const FrameFormat n = native();
    if (format.fourcc != n.fourcc || format.width != n.width || format.height != n.height)
      return error_at(info_.id, "format " + describe(format) + " not offered (offers " + describe(n) + ")");
    configured_ = true;
    return {};
  }

  Result<ExposureSetting> set_exposure(double exposure_s, double gain) override {
    if (Status s = present(); !s) return s.error();
    if (!(exposure_s > 0) || !std::isfinite(exposure_s) || !(gain > 0) || !std::isfinite(gain))
      return error_at(info_.id, "exposure and gain must be positive numbers");
    ExposureSetting accepted;
    accepted.clamped = exposure_s < exposures_.front() * (1 - 1e-9) || exposure_s > exposures_.back() * (1 + 1e-9) ||
                       std::abs(gain - 1) > 1e-9;
    // Nearest in stops: a camera's steps are what matters relative to the exposure, not in seconds.
    std::size_t best = 0;
    for (std::size_t k = 1; k < exposures_.size(); ++k)
      if (std::abs(std::log2(exposures_[k] / exposure_s)) < std::abs(std::log2(exposures_[best] / exposure_s)))
        best = k;
    if (best != current_) {
      previous_ = current_;
      current_ = best;
      stale_left_ = options_.stale_frames;
    }
    accepted.exposure_s = exposures_[best];
    accepted.gain = 1;
    return accepted;
  }

  Result<Frame> capture(double) override {
    if (Status s = present(); !s) return s.error();
    if (!configured_) return error_at(info_.id, "capture before configure");
    if (options_.vanish_after >= 0 && served_ >= static_cast<std::uint64_t>(options_.vanish_after)) {
      vanished_ = true;
      return present().error();
    }
    const std::size_t shown = stale_left_ > 0 ? previous_ : current_;
    if (stale_left_ > 0) --stale_left_;
    Frame frame;
    frame.image = shots_[shown];
    frame.exposure_confirmed = options_.metadata;
    frame.exposure_s = exposures_[options_.metadata ? shown : current_];
    frame.gain = 1;
    frame.sequence = served_++;
    return frame;
  }

  int queue_depth() const override { return options_.stale_frames; }

 private:
  FrameFormat native() const { return {"RGBA", shots_[0].width(), shots_[0].height(), {}}; }
  static std::string describe(const FrameFormat& f) {
    return f.fourcc + " " + std::to_string(f.width) + "x" + std::to_string(f.height);
  }
  Status present() const {
    if (vanished_)
      return error_at(info_.id, "the camera vanished (unplugged?) after " + std::to_string(served_) + " frames");
    return {};
  }

  CameraInfo info_;
  FixtureOptions options_;
  std::vector<ImageRgba8> shots_;
  std::vector<double> exposures_;
  std::size_t current_ = 0, previous_ = 0;
  int stale_left_ = 0;
  std::uint64_t served_ = 0;
  bool configured_ = false, vanished_ = false;
};

bool parse_int(const std::string& s, int& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size() && !s.empty();
}

}  // namespace

Result<std::pair<std::filesystem::path, FixtureOptions>> parse_fixture_id(const std::string& id) {
  const std::size_t q = id.find('?');
  const std::string folder = id.substr(0, q);
  if (folder.empty()) return Error{"fixture:" + id + ": no folder given"};
  FixtureOptions options;
  if (q != std::string::npos) {
    std::stringstream list(id.substr(q + 1));
    std::string item;
    while (std::getline(list, item, '&')) {
      const std::size_t eq = item.find('=');
      const std::string key = item.substr(0, eq), value = eq == std::string::npos ? "" : item.substr(eq + 1);
      int v = 0;
      const bool number = parse_int(value, v);
      if (key == "stale" && number && v >= 0 && v <= 64)
        options.stale_frames = v;
      else if (key == "metadata" && number && (v == 0 || v == 1))
        options.metadata = v == 1;
      else if (key == "vanish" && number && v >= 0)
        options.vanish_after = v;
      else
        return Error{"fixture:" + id + ": bad option '" + item + "' (stale=0..64, metadata=0|1, vanish=N frames)"};
    }
  }
  return std::pair{std::filesystem::path(folder), options};
}

Result<std::unique_ptr<Camera>> open_fixture_camera(const std::filesystem::path& folder) {
  return open_fixture_camera(folder, FixtureOptions{});
}

Result<std::unique_ptr<Camera>> open_fixture_camera(const std::filesystem::path& folder,
                                                    const FixtureOptions& options) {
  const std::string id = "fixture:" + folder.string();
  if (!std::filesystem::is_directory(folder)) return error_at(id, "no such device (not a folder)");
  // core/hdr's reader checks the sidecar once (sizes, increasing exposures); the shots are then read as images.
  auto bracket = read_bracket(folder / "bracket.json");
  if (!bracket) return error_at(id, bracket.error().message);
  std::vector<ImageRgba8> shots;
  for (const std::string& file : bracket->files) {
    auto image = read_png(file);
    if (!image) return error_at(id, image.error().message);
    shots.push_back(std::move(*image));
  }
  CameraInfo info{id, "fixture bracket " + folder.filename().string(), "fixture"};
  return std::unique_ptr<Camera>(
      std::make_unique<FixtureCamera>(std::move(info), options, std::move(shots), bracket->exposures));
}

}  // namespace urushi::capture
