// Nashiji pieces of an exhibit file (issue 8): an exhibit piece may carry a nashiji coat — a coat file in the
// docs/nashiji_file.md format, its path relative to the exhibit file, or the same description inline — laid over
// its mesh's UV map (surface_chart.h). This reads those coats and makes the scene the nashiji tracer draws: the
// coated pieces only (the others are not drawn: a nashiji view is of its nashiji), under the exhibit's lights,
// orbited from its home camera.
//
// Errors are one line in the exhibit's terms — the file, the piece's key, the problem:
//   "hall.json: pieces[0].nashiji: coats/cup.json: layers[1].density: must be >= 0, got -3"   (a coat file)
//   "hall.json: pieces[0].nashiji.layers[1].density: must be >= 0, got -3"                     (an inline coat)
//   "hall.json: pieces[0].mesh: cup.obj: the mesh has no texture coordinates, and a nashiji coat is laid over its UV
//   map" "hall.json: pieces: no piece has a nashiji coat"
#pragma once

#include <filesystem>

#include "core/base/result.h"
#include "core/exhibit/load.h"
#include "core/nashiji/builtin_nashiji.h"

namespace urushi {

struct NashijiExhibit {
  NashijiScene scene;  // the coated pieces as surfaces, the lights, the camera's target, home pitch and distance
  float home_yaw_deg = 0.0f;
  Exhibit exhibit;
};

// A piece's motif: the coat's own (panel.motif), or else the alpha of the piece's makie texture file (its
// metal coverage p, drawn with the piece's BRDF); the built-in makie pattern is not drawn under nashiji.
// Lights fixed to the camera are placed where they are at the home pose.
Result<NashijiExhibit> nashiji_exhibit(const LoadedExhibit& loaded);

// read_exhibit, load_exhibit, then nashiji_exhibit.
Result<NashijiExhibit> read_nashiji_exhibit(const std::filesystem::path& file);

}  // namespace urushi
