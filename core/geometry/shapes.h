// Procedural lacquer ware for tests, benchmarks and the demo, so urushi renders something real without any
// asset files. Sizes are metres; every shape stands on y = 0 (the quad and sphere are centred on the origin
// instead), +y is up, the front faces +z. Triangles are counter-clockwise seen from outside; normals are
// smooth across smooth surface and split at real creases (the foot ring's corners), where each side gets
// its own vertices. Bowl, box body, lid, tray and sphere are closed solids (watertight once coincident
// crease and seam vertices are welded by position).
//
// UV layout — all coordinates lie in [0,1]; OpenGL convention, v = 0 is the bottom row of the image:
//  * Turned shapes (bowl, sphere): u = angle / 2pi around the y axis, starting at +z and turning towards
//    +x, with the seam duplicated (u = 0 and u = 1 are separate vertices); v = arc length along the
//    cross-section profile / total profile length. For the bowl the profile runs from the centre of the
//    underside (v = 0) out across the underside, around the foot ring, up the outer wall, over the lip, down
//    the inner wall and across the inner floor to its centre (v = 1); bowl_uv_layout() gives where each part
//    starts, e.g. to paint a band just below the rim. Arc-length v means no stretch along the profile; along
//    u a texel covers less surface near the axis, unavoidably for a wrap.
//  * Swept shapes (box body, lid, tray): flat faces — the lid top, the tray floor, undersides, the box's
//  inner
//    floor — get a top-down planar map: u = 0 at the left (-x), v = 0 at the front (+z), the flat face's own
//    extent filling [0,1]^2, so the makie picture lies on the lid top upright for a viewer in front. All
//    other faces (rounded edges, walls, rims) get an arc-length wrap: u around the plan outline (seam at the
//    back centre), v along the profile. Planar and wrapped parts meet at duplicated vertices.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

#include "core/base/result.h"
#include "core/geometry/mesh.h"

namespace urushi {

// A soup bowl (wan): a thin wall curving up from a foot ring to a rounded lip. The foot ring is a short
// cylinder ring under the bowl; inside it the underside is recessed (the foot's own floor). Out-of-range
// values are clamped to something that still builds a valid solid.
struct BowlShape {
  float radius = 0.060f;           // outer radius at the rim
  float height = 0.068f;           // foot sole (y = 0) to the top of the lip
  float wall_thickness = 0.0035f;  // also the bottom's thickness and the lip's diameter
  float foot_radius = 0.030f;      // outer radius of the foot ring
  float foot_height = 0.009f;
  float foot_thickness = 0.004f;  // radial thickness of the foot ring
  float fullness = 0.55f;         // 0.1 (conical) .. 0.9 (boxy): how the outer wall bulges
  int segments = 200;             // around the axis
  int profile_segments = 126;     // along the whole cross-section; denser on the curved parts

  // Default dimensions with segments chosen for about `triangles` triangles: within 0.3% from 2,000 up,
  // about 1% down to a few hundred; the coarsest bowl has 240.
  static BowlShape with_triangle_budget(std::size_t triangles);
  // Exactly what make_bowl produces: segments * (2 * profile_segments - 2), after clamping.
  std::size_t triangle_count() const;
};

Mesh make_bowl(const BowlShape& shape = {});

// Where each part of the bowl's profile starts in v (see the UV layout above).
struct BowlUvLayout {
  float foot_ring;    // end of the recessed underside
  float outer_wall;   // top of the foot ring's outside
  float lip;          // top of the outer wall
  float inner_wall;   // end of the lip
  float inner_floor;  // bottom of the inner wall
};
BowlUvLayout bowl_uv_layout(const BowlShape& shape = {});

// A makie jewellery box: a hollow body with rounded vertical corners and slightly rounded top and bottom
// edges, and a covering lid (kabuse-buta) whose skirt slips over the body with a small gap, so the lid is
// slightly larger and overhangs the body by lid_gap + wall_thickness. The lid's inner ceiling rests on the
// body's rim. Both are closed solids, returned separately so the demo can lift the lid.
struct BoxShape {
  float width = 0.16f;            // body, outside, along x
  float depth = 0.12f;            // body, outside, along z
  float height = 0.09f;           // closed box: bottom to lid top
  float corner_radius = 0.014f;   // the body's vertical corners, in plan
  float edge_radius = 0.0015f;    // top and bottom edges of body and lid
  float wall_thickness = 0.004f;  // body walls and floor, lid skirt and top
  float lid_height = 0.028f;      // lid top down to the skirt's lower edge
  float lid_gap = 0.0004f;        // between the skirt and the body wall
  float spacing = 0.004f;         // target edge length on flat and straight parts
  int arc_segments = 6;           // per quarter turn of any rounding
};

struct BoxMeshes {
  Mesh body;
  Mesh lid;
};

BoxMeshes make_box(const BoxShape& shape = {});

// A shallow rectangular tray with rounded corners and a raised rim rounded over the top, the floor meeting
// the rim in a concave fillet (the cup-on-tray scene). The floor's planar uv is where a pattern goes.
struct TrayShape {
  float width = 0.36f;
  float depth = 0.26f;
  float height = 0.026f;         // to the top of the rim
  float corner_radius = 0.035f;  // outer wall, in plan
  float rim_thickness = 0.008f;
  float floor_thickness = 0.005f;
  float floor_fillet = 0.008f;  // radius where the floor meets the rim
  float edge_radius = 0.002f;   // the bottom's outer edge
  float spacing = 0.006f;
  int arc_segments = 6;
};

Mesh make_tray(const TrayShape& shape = {});

// A natsume, the lathe-turned tea caddy nashiji is classically sprinkled over: a squat cylinder with a gently
// bulging wall, rounded foot and shoulder, and a flat top (its lid, seamless here: the lid line is not
// modelled). A closed solid standing on y = 0, revolved as the bowl is (u = angle / 2pi from +z towards +x,
// seam duplicated; v = arc length from the centre of the underside, v = 0, over the foot, up the wall and
// over the shoulder to the centre of the top, v = 1), so |dP/dv| is the profile's length everywhere and
// |dP/du| = 2pi times the radius.
struct NatsumeShape {
  float radius = 0.034f;  // at the foot and the shoulder
  float height = 0.072f;
  float bulge = 0.0025f;           // how far the wall's middle stands out beyond radius
  float foot_radius = 0.004f;      // the rounding of the foot's edge
  float shoulder_radius = 0.009f;  // the rounding from the wall into the top
  int segments = 256;              // around the axis
  float spacing = 0.0012f;         // target edge length along the profile
};

Mesh make_natsume(const NatsumeShape& shape = {});

// A UV sphere centred on the origin, poles on the y axis: `segments` around, `rings` from pole to pole;
// segments * (2 * rings - 2) triangles.
Mesh make_sphere(float radius = 1.0f, int segments = 64, int rings = 32);

// Two triangles in the z = 0 plane centred on the origin, normal +z, uv (0,0) at the bottom-left (-x, -y)
// and (1,1) at the top-right.
Mesh make_quad(float width = 1.0f, float height = 1.0f);

// The shapes by name, for the command line, at one common scale (a 12 cm bowl, sphere and quad):
// "bowl" (50,000 triangles), "box" (body and lid in one mesh), "tray", "sphere", "quad".
Result<Mesh> make_builtin_shape(std::string_view name);
std::span<const std::string_view> builtin_shape_names();

}  // namespace urushi
