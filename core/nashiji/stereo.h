// Nashiji in stereo (paper §2.4, §5, Fig. 7): each eye sees a flake at its own depth under the refracting coat,
// and the same flake can be bright for one eye and dark for the other (§5's rivalry), so a pair of pictures
// shows the depth that no single glint model can. Two parallel cameras stand `interocular_m`
// apart along the view's x axis; each has an off-axis frustum, sheared so that the plane `convergence_m` in
// front of the cyclopean eye has zero disparity — a stereo display's screen plane, where surface marks stay
// put and flakes below it recede. The pair is then shown side by side (left | right for parallel viewing,
// right | left for cross-eyed viewing) or as one red–cyan anaglyph: Dubois' least-squares projection of the
// two eyes' linear colours onto what each filter of the glasses passes.
#pragma once

#include <glm/glm.hpp>
#include <utility>

#include "core/image/image.h"

namespace urushi {

struct EyeView {
  glm::mat4 view, projection;
};
struct StereoRig {
  float interocular_m = 0.064f;
  float convergence_m = 0.5f;
};
// {view, projection} for the left eye, then the right, about the cyclopean `view`.
std::pair<EyeView, EyeView> stereo_views(const glm::mat4& view, float fov_y_deg, float aspect, float near, float far,
                                         const StereoRig& rig);

// The pair in one picture, as wide as both.
ImageRgba8 side_by_side(const ImageRgba8& left, const ImageRgba8& right, bool cross_eyed);
// The red–cyan anaglyph, as large as the smaller eye, in linear light (Dubois 2001).
ImageRgba8 anaglyph(const ImageRgba8& left, const ImageRgba8& right);

}  // namespace urushi
