#include "platform/capture/bracketing.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <system_error>

#include "core/base/atomic_file.h"
#include "core/base/read_file.h"
#include "core/image/png.h"

namespace urushi::capture {
namespace {

namespace fs = std::filesystem;

// Codes this far from black and white are trusted to have moved with the exposure (not noise, not clipped).
constexpr int kLowCode = 16, kHighCode = 239;

const std::array<double, 256>& srgb_to_linear() {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> t{};
    for (int z = 0; z < 256; ++z) {
      const double c = z / 255.0;
      t[z] = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    }
    return t;
  }();
  return table;
}

// log2 of the median brightness ratio frame / reference over channels well exposed in both; nullopt if too few.
std::optional<double> log2_brightness_ratio(const ImageRgba8& frame, const ImageRgba8& reference) {
  const auto& lin = srgb_to_linear();
  std::vector<float> ratios;
  const auto a = frame.pixels(), b = reference.pixels();
  // Every 7th pixel is plenty for a median and keeps this cheap on 12-megapixel frames.
  for (std::size_t i = 0; i < a.size(); i += 7)
    for (int c = 0; c < 3; ++c) {
      const int za = c == 0 ? a[i].r : c == 1 ? a[i].g : a[i].b;
      const int zb = c == 0 ? b[i].r : c == 1 ? b[i].g : b[i].b;
      if (za >= kLowCode && za <= kHighCode && zb >= kLowCode && zb <= kHighCode)
        ratios.push_back(static_cast<float>(std::log2(lin[za] / lin[zb])));
    }
  if (ratios.size() < 16) return std::nullopt;
  auto mid = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
  std::nth_element(ratios.begin(), mid, ratios.end());
  return *mid;
}

Status write_sidecar(const fs::path& path, const std::vector<Shot>& shots, bool complete, int planned) {
  nlohmann::json doc;
  doc["format"] = "urushi-bracket 1";
  doc["complete"] = complete;
  doc["planned_shots"] = planned;
  doc["shots"] = nlohmann::json::array();
  for (const Shot& s : shots)
    doc["shots"].push_back({{"file", s.file},
                            {"exposure_s", s.exposure_s},
                            {"requested_s", s.requested_s},
                            {"gain", s.gain},
                            {"exposure_confirmed", s.confirmed},
                            {"clamped", s.clamped},
                            {"dropped_frames", s.dropped}});
  const std::string text = doc.dump(2) + "\n";
  return write_file_atomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

}  // namespace

std::vector<double> bracket_exposures(const BracketOptions& options) {
  std::vector<double> out;
  for (int k = 0; k < options.shots; ++k)
    out.push_back(options.middle_exposure_s * std::exp2(options.stops * (k - (options.shots - 1) / 2.0)));
  return out;
}

bool bracket_incomplete(const fs::path& sidecar) {
  auto bytes = read_file(sidecar);
  if (!bytes) return false;
  const auto doc = nlohmann::json::parse(reinterpret_cast<const char*>(bytes->data()),
                                         reinterpret_cast<const char*>(bytes->data() + bytes->size()), nullptr, false);
  return doc.is_object() && doc.contains("complete") && doc["complete"].is_boolean() && !doc["complete"].get<bool>();
}

Result<BracketResult> take_bracket(Camera& camera, const BracketOptions& options, const fs::path& folder,
                                   const ShotCallback& on_shot) {
  const std::string& id = camera.info().id;
  if (options.shots < 2) return error_at(id, "a bracket needs at least 2 shots");
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return error_at(folder.string(), "cannot create the folder: " + ec.message());

  BracketResult result;
  result.sidecar = folder / "bracket.json";
  const std::vector<double> requested = bracket_exposures(options);
  const int planned = options.shots;
  std::optional<ExposureSetting> previous_setting;
  ImageRgba8 reference;  // the last shot kept, for the brightness check
  int width = 0, height = 0;

  auto kept = [&](const std::string& problem) {
    const std::size_t n = result.shots.size();
    return Error{problem + "; " + std::to_string(n) + " of " + std::to_string(planned) + " shots kept in " +
                 folder.string() + (n ? " (bracket.json marked incomplete)" : "")};
  };

  for (int k = 0; k < planned; ++k) {
    auto setting = camera.set_exposure(requested[k], options.gain);
    if (!setting) return kept(setting.error().message);
    if (setting->clamped)
      result.notes.push_back(id + ": exposure " + exposure_text(requested[k]) + " gain " +
                             std::to_string(options.gain) + " outside the camera's range, used " +
                             exposure_text(setting->exposure_s) + " gain " + std::to_string(setting->gain));
    if (!result.shots.empty() && setting->exposure_s <= result.shots.back().exposure_s * (1 + 1e-6)) {
      result.notes.push_back(id + ": shot at " + exposure_text(requested[k]) + " skipped: the camera gave " +
                             exposure_text(setting->exposure_s) + ", no longer than the previous shot");
      continue;
    }
    const double old_s = previous_setting ? previous_setting->exposure_s : 0;
    const double expected_log2 =
        result.shots.empty() ? 0 : std::log2(setting->exposure_s / result.shots.back().exposure_s);
    const int min_drops = camera.queue_depth() + 2;
    const auto start = std::chrono::steady_clock::now();
    int dropped = 0;
    std::optional<Frame> chosen;
    while (!chosen) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (dropped > options.max_settle_frames || elapsed > options.settle_timeout_s)
        return kept(id + ": the exposure change to " + exposure_text(setting->exposure_s) +
                    " never showed in the frames (" + std::to_string(dropped) + " frames in " +
                    std::to_string(static_cast<int>(elapsed)) + " s)");
      auto frame = camera.capture(std::max(0.5, options.settle_timeout_s - elapsed));
      if (!frame) return kept(frame.error().message);
      if (width == 0) {
        width = frame->image.width();
        height = frame->image.height();
      } else if (frame->image.width() != width || frame->image.height() != height) {
        return kept(id + ": frame of " + std::to_string(frame->image.width()) + "x" +
                    std::to_string(frame->image.height()) + ", expected " + std::to_string(width) + "x" +
                    std::to_string(height));
      }
      bool fresh = false;
      if (frame->exposure_confirmed) {
        // The frame says what it was taken with: nearer the new setting than the old one (or, for the first
        // shot, within a quarter stop of it).
        const double to_new = std::abs(std::log2(frame->exposure_s / setting->exposure_s));
        fresh = old_s > 0 ? to_new < std::abs(std::log2(frame->exposure_s / old_s)) : to_new < 0.25;
      } else if (dropped >= min_drops) {
        fresh = true;
        if (!reference.empty() && expected_log2 > 0)
          if (auto moved = log2_brightness_ratio(frame->image, reference)) fresh = *moved > expected_log2 / 2;
      }
      if (fresh)
        chosen = std::move(*frame);
      else
        ++dropped;
    }

    Shot shot;
    shot.file = "shot_" + std::to_string(result.shots.size()) + ".png";
    shot.requested_s = requested[k];
    shot.exposure_s = chosen->exposure_confirmed ? chosen->exposure_s : setting->exposure_s;
    shot.gain = chosen->exposure_confirmed ? chosen->gain : setting->gain;
    shot.confirmed = chosen->exposure_confirmed;
    shot.clamped = setting->clamped;
    shot.dropped = dropped;
    if (Status s = write_png(folder / shot.file, chosen->image); !s) return kept(s.error().message);
    result.shots.push_back(shot);
    if (Status s = write_sidecar(result.sidecar, result.shots, false, planned); !s) return kept(s.error().message);
    reference = std::move(chosen->image);
    previous_setting = *setting;
    if (on_shot) on_shot(shot, k, planned);
  }
  if (result.shots.size() < 2) return kept(id + ": fewer than 2 distinct exposures within the camera's range");
  if (Status s = write_sidecar(result.sidecar, result.shots, true, planned); !s) return kept(s.error().message);
  return result;
}

std::string exposure_text(double s) {
  char buffer[32];
  if (s < 1)
    std::snprintf(buffer, sizeof buffer, "1/%.4g s", 1 / s);
  else
    std::snprintf(buffer, sizeof buffer, "%.4g s", s);
  return buffer;
}

}  // namespace urushi::capture
