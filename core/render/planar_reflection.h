// Planar reflections (issue 21, item 4): a flat coated piece (Piece::mirror, the tray) mirrors the pieces standing
// on it, by the classic fixed-function technique (Kilgard's stencilled reflections) in a frame of its own:
//
//   1. every piece drawn depth-only, then the mirror's face again with colour and depth writes off, depth test
//      LEQUAL, stencil ALWAYS/REPLACE 1: the stencil marks the face's visible pixels (docs/fixed_function.md §21);
//   2. the depth cleared and every piece drawn mirrored across the face's plane — the model-view R·view·model,
//      front faces clockwise (R turns the winding), GL_CLIP_PLANE0 on the plane (§20) so that nothing below it is
//      mirrored up — with stencil EQUAL 1;
//   3. the face drawn once more, untextured and unlit, blended SRC_ALPHA, ONE_MINUS_SRC_ALPHA with colour 0 and
//      alpha 1 − F: each pixel of the mirror image is scaled by the coat's reflectance F(θ) at the mirror
//      (Schlick from the coat's ior, times its strength, per vertex of the face as coat_transmittance.h does);
//   4. that frame is added to the kiosk's resolved picture, after the shadow masks: radiance = face + F·mirrored.
//
// The image is drawn at one sample a pixel and with trilinear filtering whatever the frame's quality: it is a few
// percent of the floor's radiance, where neither its aliased edges nor the makie's anisotropy show.
//
// The mirrored draw is a whole scene of its own: mirrored pieces lit by mirrored lights, seen by the real camera,
// which is physically the same picture as the real pieces seen from the camera's mirror image. The sphere maps
// live in eye space and sphere-map texgen reads the eye-space normal and view: in the mirrored scene both are the
// mirror images of the real ones, so each map must be made for the mirrored lights (and the mirrored room), not
// reused — reused, the gold of the box's mirror image would show the highlight of the light's own side. R is its
// own inverse transpose, so GL's normal matrix mirrors the normals, and n·v and n·l are the real ones.
//
// The coat's roughness does not blur the image: polished urushi's GGX α of 0.06 spreads it by a few pixels at the
// box's foot and about ten at its top, but the image is F ≈ 0.08 of black lacquer there, where a blur moves codes
// by about one for the price of filtering it once more (docs/fidelity.md, "Reflections").
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <span>
#include <vector>

#include "core/geometry/mesh.h"
#include "core/render/room_light.h"
#include "core/spheremap/sphere_map.h"

namespace urushi {

// A plane as GL's (a, b, c, d): the points p with dot(plane, (p, 1)) = 0; (a, b, c) the unit normal of the side
// the face looks to, which dot(plane, (p, 1)) > 0 holds.
glm::vec4 plane_of(const glm::vec3& normal, float offset);
// The same plane after `m` (an affine map): points m·p lie on it. Renormalised to a unit normal.
glm::vec4 transform_plane(const glm::mat4& m, const glm::vec4& plane);

// The reflection across `plane` (unit normal), R = I − 2nnᵀ with its translation: R·R = I, det R = −1.
glm::mat4 reflection_matrix(const glm::vec4& plane);

// The triangles of `mesh` that lie on `plane` (every corner within `tolerance` of it) and face its side: the
// face that mirrors, drawn to mark the stencil and to weight the image. Same vertices, fewer triangles.
Mesh face_on_plane(const Mesh& mesh, const glm::vec4& plane, float tolerance);

// One mirror as one frame sees it, in eye space.
struct MirrorView {
  glm::vec4 plane{0.0f};    // the face's plane
  glm::mat4 reflect{1.0f};  // reflection_matrix(plane): eye space to eye space
  // GL_CLIP_PLANE0 of the mirrored draw: keeps what lies beneath the face (where the mirrored pieces stand), less
  // a margin, so that the face itself and the bases standing on it are never drawn into their own mirror image.
  glm::vec4 clip{0.0f};
};

// The mirror of the face `plane` (the mesh's own space) of a piece drawn with `model_view`, or none when the
// camera (the eye space origin) is not on the side the face looks to. `margin` in the plane's units.
std::optional<MirrorView> mirror_view(const glm::mat4& model_view, const glm::vec4& plane, float margin);

// Eye-space lights (and the room, RoomLight) as the mirrored scene has them.
std::vector<SphereLight> mirrored_lights(std::span<const SphereLight> lights, const glm::mat4& reflect);
RoomLight mirrored_room(const RoomLight& room, const glm::mat4& reflect);

// Per vertex of `face` drawn with `model_view`: (0, 0, 0, 1 − strength · F(n·v)), F the coat's Schlick
// reflectance of index `ior`, n the face's eye-space normal (unit, `plane`'s), v towards the eye: the blend's
// colour in step 3 above.
void mirror_weights(const Mesh& face, const glm::mat4& model_view, const glm::vec4& plane, float ior, float strength,
                    std::vector<glm::vec4>& out);

}  // namespace urushi
