#include "tools/synth/makie_fixtures.h"

#include <nlohmann/json.hpp>

#include "core/base/atomic_file.h"
#include "core/image/exr.h"

namespace urushi::synth {
namespace {

Status write_text(const std::filesystem::path& path, const std::string& text) {
  return write_file_atomically(path, std::as_bytes(std::span(text)));
}

nlohmann::ordered_json camera_json(const CameraModel& camera) {
  nlohmann::ordered_json channels = nlohmann::ordered_json::array();
  const char* names[3] = {"red", "green", "blue"};
  for (int c = 0; c < 3; ++c)
    channels.push_back({{"channel", names[c]},
                        {"gamma", camera.response[c].gamma},
                        {"toe", camera.response[c].toe},
                        {"shoulder", camera.response[c].shoulder},
                        {"saturation_exposure", camera.saturation_exposure[c]}});
  return {{"model",
           "x = E*dt/saturation_exposure; electrons = x*full_well + shot + read noise; clip to [0,1]; "
           "v = shoulder(toe_gamma(x)); code = round(v*(levels-1)); see tools/synth/camera.h"},
          {"full_well_electrons", camera.full_well},
          {"read_noise_electrons", camera.read_noise},
          {"channels", channels}};
}

}  // namespace

Status write_makie_fixtures(const std::filesystem::path& folder, const MakieFixtureOptions& options) {
  const std::vector<double> exposures = bracket_exposures(options.shortest_s, options.shots);
  BracketOptions bracket{exposures, "shot_", options.sixteen_bit, options.seed, options.threads};

  const MakieItem item = draw_makie_item(options.design, options.width, options.height, options.threads);
  if (Status s = write_bracket(folder, options.camera, item.radiance, bracket); !s) return s;

  std::vector<Finish> samples = options.design.urushi;
  samples.push_back(options.design.metal);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const ImageRgbaF sample =
        draw_colour_sample(samples[k].colour, options.design.variation, options.sample_size, options.design.seed, k);
    BracketOptions sample_bracket = bracket;
    sample_bracket.seed = options.seed + 1 + k;  // noise independent of the item's
    if (Status s = write_bracket(folder / "samples" / samples[k].name, options.camera, sample, sample_bracket); !s)
      return s;
  }

  const auto g = options.camera.true_log_response(256);
  nlohmann::ordered_json urushi = nlohmann::ordered_json::array();
  for (const Finish& f : options.design.urushi)
    urushi.push_back({{"name", f.name}, {"c", f.colour}, {"sample", "samples/" + f.name + "/bracket.json"}});
  const nlohmann::ordered_json truth = {
      {"format", "urushi-makie-truth 1"},
      {"size", {options.width, options.height}},
      {"bracket", "bracket.json"},
      {"exposures_s", exposures},
      {"bits", options.sixteen_bit ? 16 : 8},
      {"radiance_units",
       "linear RGB radiance under the shoot's illumination; sensor exposure = radiance * "
       "exposure_s"},
      {"urushi", urushi},
      {"metal",
       {{"name", options.design.metal.name},
        {"m", options.design.metal.colour},
        {"sample", "samples/" + options.design.metal.name + "/bracket.json"}}},
      {"colour_variation", options.design.variation},
      {"maps", {{"radiance", "truth_radiance.exr"}, {"p", "truth_p.exr"}, {"q", "truth_q.exr"}}},
      {"response", {{"levels", 256}, {"g_red", g[0]}, {"g_green", g[1]}, {"g_blue", g[2]}}},
      {"camera", camera_json(options.camera)},
      {"seed", options.seed}};
  if (Status s = write_text(folder / "truth.json", truth.dump(2) + "\n"); !s) return s;
  if (Status s = write_text(folder / "truth_response.txt", format_response_file(g)); !s) return s;
  if (Status s = write_exr(folder / "truth_radiance.exr", item.radiance, ExrPixelType::Half); !s) return s;
  if (Status s = write_exr(folder / "truth_p.exr", item.p, ExrPixelType::Float); !s) return s;
  return write_exr(folder / "truth_q.exr", item.q, ExrPixelType::Float);
}

}  // namespace urushi::synth
