// Nashiji coat files: JSON documents ("format": "urushi-nashiji 1") describing a flat nashiji panel — its
// size, an optional makie motif, the top varnish, the ground and every layer's flake distributions — so that
// a user can set the distributions of paper §5 without recompiling. docs/nashiji_file.md is the schema.
//
// Reading is strict for the same reason exhibit files are (core/exhibit/parse.h): a typo that fell back to a
// default would silently render a different coat. Every key is optional (its default is that of
// default_nashiji_coat() / NashijiLayer{}), but unknown keys, wrong types and values out of coat.h's ranges
// are refused, and the whole description then goes through validate(coat, area, budget), so that flakes too
// large for their layer, a density map that does not decode or a flake count over the memory budget are
// found here, before any flake is made. Every problem comes back as one line, named by the file's own keys:
//   "lid.json: layers[1].density: must be >= 0, got -3"
// Units in the file are those of exhibit files: metres, degrees (the tilt), per-metre absorption, flakes
// per m²; paths are relative to the file's folder.
#pragma once

#include <cstddef>
#include <filesystem>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <string_view>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/nashiji/coat.h"
#include "core/nashiji/nashiji_tracer.h"

namespace urushi {

inline constexpr const char* kNashijiFormat = "urushi-nashiji 1";

// Coat files larger than this are refused unread: a description is a page of settings, not data.
inline constexpr std::uintmax_t kMaxNashijiFileBytes = std::uintmax_t{1} << 20;

// What a coat file describes: the parts of a NashijiPanel that are the piece's, not the scene's (the
// placement, lights and camera stay the command's). Density maps are in coat.layers[i].density_map, as files
// when read (resolved paths) or as pictures in memory (the built-in lid's).
struct NashijiDescription {
  glm::dvec2 size_m{0.10, 0.06};
  NashijiCoat coat = default_nashiji_coat();
  std::filesystem::path motif_file;                // as read (resolved); empty when there is none or it is in memory
  std::shared_ptr<const ImageRgbaF> motif;         // alpha = the metal's coverage p (NashijiPanel::motif); may be null
  std::string motif_brdf = "gold-metallic-paint";  // a core/brdf preset
};

// `text` is the content of `file`; relative paths resolve against file's folder and errors name `file`. The
// motif is decoded; density maps are decoded by validate (checked, then dropped: the tracer reads them again).
Result<NashijiDescription> parse_nashiji(std::string_view text, const std::filesystem::path& file,
                                         std::size_t flake_budget = kDefaultFlakeBudget);
Result<NashijiDescription> read_nashiji(const std::filesystem::path& file,
                                        std::size_t flake_budget = kDefaultFlakeBudget);

// Writes `description` to `file` with every key, defaults included. Pictures held in memory (the motif,
// density maps) are written beside it as 16-bit PNGs named "<stem>-motif.png" and "<stem>-density-N.png"
// (one per distinct picture), and the file names them; file paths are written relative to file's folder.
// read_nashiji of the result gives the description back (pictures to 16-bit precision).
Status write_nashiji(const NashijiDescription& description, const std::filesystem::path& file);

// The built-in lid's description (builtin_nashiji.h), for `urushi nashiji --write-coat`.
NashijiDescription builtin_nashiji_description();

// The panel to trace: the description's coat, size and motif (its BRDF made from the preset), lying flat and
// centred on the room's origin as the built-in lid does (slab x → room x, slab y → room −z, z → room +y).
Result<NashijiPanel> nashiji_panel(const NashijiDescription& description);

}  // namespace urushi
