#include "core/exhibit/load.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

#include "core/base/quote.h"
#include "core/brdf/brdf_source.h"
#include "core/exhibit/parse.h"
#include "core/geometry/obj.h"
#include "core/geometry/shapes.h"
#include "core/image/image_io.h"

namespace urushi {

Result<Mesh> make_exhibit_shape(std::string_view name) {
  if (name == "box-body") return make_box().body;
  if (name == "box-lid") return make_box().lid;
  if (name == "cup") {
    // A yunomi-like cup for the cup-on-tray scene (paper Fig. 9): taller than wide, fuller wall.
    BowlShape cup;
    cup.radius = 0.040f;
    cup.height = 0.075f;
    cup.foot_radius = 0.024f;
    cup.foot_height = 0.007f;
    cup.fullness = 0.72f;
    cup.segments = 128;
    cup.profile_segments = 80;
    return make_bowl(cup);
  }
  if (name == "natsume") return make_natsume();  // the nashiji tea caddy (core/nashiji's built-in piece)
  return make_builtin_shape(name);
}

Result<LoadedExhibit> load_exhibit(const Exhibit& exhibit) {
  const std::string file = exhibit.source.empty() ? std::string("built-in exhibit") : exhibit.source.string();
  const auto fail = [&](std::size_t piece, const char* key, const Error& error) {
    return Error{file + ": pieces[" + std::to_string(piece) + "]." + key + ": " + error.message};
  };

  // Shared by every piece that names the same file, shape or BRDF.
  std::map<std::string, std::shared_ptr<const Mesh>> meshes;
  std::map<std::filesystem::path, std::shared_ptr<const ImageRgba8>> textures;
  std::map<std::string, BrdfPtr> brdfs;
  std::uintmax_t texture_total = 0;

  LoadedExhibit loaded{exhibit, {}};
  for (std::size_t i = 0; i < exhibit.pieces.size(); ++i) {
    const Piece& piece = exhibit.pieces[i];
    LoadedPiece out;
    out.model = placement_matrix(piece.placement);

    const std::string mesh_key = piece.shape.empty() ? "file:" + piece.mesh.string() : "shape:" + piece.shape;
    if (auto it = meshes.find(mesh_key); it != meshes.end()) {
      out.mesh = it->second;
    } else {
      auto mesh = piece.shape.empty() ? load_obj(piece.mesh) : make_exhibit_shape(piece.shape);
      if (!mesh) return fail(i, piece.shape.empty() ? "mesh" : "shape", mesh.error());
      if (mesh->triangles.empty()) return fail(i, "mesh", Error{piece.mesh.string() + ": no triangles"});
      out.mesh = meshes[mesh_key] = std::make_shared<const Mesh>(std::move(*mesh));
    }

    if (piece.texture == TextureKind::kFile) {
      if (auto it = textures.find(piece.texture_file); it != textures.end()) {
        out.texture = it->second;
      } else {
        // The texture budget, not the photo default, bounds what a header may claim: raising
        // kiosk.texture_budget_mb is how a curator admits a 16k texture.
        const auto max_pixels = static_cast<std::int64_t>(std::max<std::uintmax_t>(
            kDefaultPixelBudget, (std::uintmax_t{1} << 20) / 4 * exhibit.kiosk.texture_budget_mb));
        auto image = read_image_rgba8(piece.texture_file, max_pixels);
        if (!image) return fail(i, "texture", image.error());
        // The parser checked the headers; the decoded sizes are checked again in case a file changed since.
        texture_total += texture_bytes(image->width(), image->height());
        if (image->width() > kMaxTextureSide || image->height() > kMaxTextureSide ||
            texture_total > (static_cast<std::uintmax_t>(exhibit.kiosk.texture_budget_mb) << 20))
          return fail(i, "texture", Error{piece.texture_file.string() + ": over the texture size or memory budget"});
        out.texture = textures[piece.texture_file] = std::make_shared<const ImageRgba8>(std::move(*image));
      }
    }
    out.builtin_texture = piece.texture == TextureKind::kBuiltin;

    if (piece.mirror) {
      const std::vector<FlatRegion> regions = flat_regions(*out.mesh, out.model);
      out.mirror = mirror_face(regions, {0, 1, 0}, kMinMirrorShare);
      if (!out.mirror) {
        double largest = 0;
        for (const FlatRegion& r : regions)
          if (glm::dot(r.normal, glm::vec3(0, 1, 0)) >= 0.5f) largest = std::max(largest, r.share);
        char share[96];
        std::snprintf(share, sizeof share, "its largest is %.0f %% of its surface; a mirror needs %.0f %%",
                      100 * largest, 100 * kMinMirrorShare);
        return fail(
            i, "mirror",
            Error{quote_token(piece.name) + " has no flat face looking up to mirror the others in (" + share + ")"});
      }
    }

    if (auto it = brdfs.find(piece.brdf); it != brdfs.end()) {
      out.brdf = it->second;
    } else {
      auto brdf = load_brdf(piece.brdf);
      if (!brdf) return fail(i, "brdf", brdf.error());
      out.brdf = brdfs[piece.brdf] = *brdf;
    }
    loaded.pieces.push_back(std::move(out));
  }
  return loaded;
}

}  // namespace urushi
