// From an Exhibit (settings and paths) to what the renderer draws: meshes, decoded makie textures and BRDFs,
// each loaded once however many pieces share it. Errors keep the exhibit's shape, "<exhibit file>:
// <key>: <what the loader said>", e.g. "hall.json: pieces[1].mesh: cup.obj:12: face index 9 out of range".
// Nothing here draws: the built-in makie pattern stays a flag (LoadedPiece::builtin_texture) for the renderer,
// which makes it (and decomposes it) at kBuiltinMakieTextureSize.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "core/base/result.h"
#include "core/brdf/brdf.h"
#include "core/exhibit/exhibit.h"
#include "core/geometry/flat_region.h"
#include "core/geometry/mesh.h"
#include "core/image/image.h"

namespace urushi {

struct LoadedPiece {
  std::shared_ptr<const Mesh> mesh;           // in the piece's own space, as the OBJ or the shape has it
  glm::mat4 model{1.0f};                      // placement_matrix(piece.placement): piece space to room space
  std::shared_ptr<const ImageRgba8> texture;  // TextureKind::kFile only, rows top-down as the file stores them
  bool builtin_texture = false;               // TextureKind::kBuiltin: the renderer's procedural pattern
  BrdfPtr brdf;                               // the metal's BRDF (load_brdf)
  std::optional<FlatRegion> mirror;           // Piece::mirror: the face that mirrors, in room space
};

// The share of a mirror piece's surface its flat face must cover: the tray's floor is 32 %, the bowl's
// largest flat face (its inside bottom) 5 %.
inline constexpr double kMinMirrorShare = 0.2;

struct LoadedExhibit {
  Exhibit exhibit;
  std::vector<LoadedPiece> pieces;  // in the order of exhibit.pieces
};

Result<LoadedExhibit> load_exhibit(const Exhibit& exhibit);

// A built-in shape of exhibit_shape_names(): core/geometry's shapes, the jewellery box's body and lid apart, and
// a tea cup (a taller, narrower bowl of about 20,000 triangles). Standing on y = 0, metres.
Result<Mesh> make_exhibit_shape(std::string_view name);

}  // namespace urushi
