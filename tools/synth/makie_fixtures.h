// The folder of makie fixtures: the item's bracket, one bracket per colour sample, and the ground truth. Layout
// (all names relative to the folder):
//   bracket.json, shot_0.png .. shot_{N-1}.png        the item, N exposures one stop apart
//   samples/<name>/bracket.json, shot_k.png           one bracket per urushi colour and one of the metal, same
//                                                     camera and exposures (the paper's colour samples, 4.1)
//   truth.json                                        colours, exposures, the camera's true g(z), the camera model
//   truth_response.txt                                the same g(z) as a response file (`urushi hdr` format)
//   truth_radiance.exr                                T, RGB, half float (0.05 % steps, far below the noise)
//   truth_p.exr, truth_q.exr                          p (R=G=B), q_1..q_3 (R, G, B); 32-bit float; A = 1
#pragma once

#include <cstdint>
#include <filesystem>

#include "core/base/result.h"
#include "tools/synth/camera.h"
#include "tools/synth/makie_item.h"

namespace urushi::synth {

struct MakieFixtureOptions {
  int width = 320, height = 240;
  int shots = 9;
  // 1/512 s: the solid gold stays below saturation in the shortest shot, the black lacquer reaches mid-codes in
  // the longest (1/2 s).
  double shortest_s = 1.0 / 512.0;
  bool sixteen_bit = false;
  int sample_size = 48;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  MakieDesign design;
  CameraModel camera;
};

Status write_makie_fixtures(const std::filesystem::path& folder, const MakieFixtureOptions& options);

}  // namespace urushi::synth
