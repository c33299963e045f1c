// The environments the project makes itself (issue 21, item 5), so that an exhibit has soft room light without
// an HDR photograph of its gallery: each is a box room around the piece — floor, four walls and a ceiling — with
// rectangles of light on its faces, rendered to the panorama an OpenEXR would hold (environment_map.h's layout).
//
//   "gallery"  a museum room: a ceiling of nine diffuse light panels over warm grey walls washed brighter towards
//              the top, a dark wooden floor; soft light from above, the way a case stands in a gallery;
//   "studio"   a photographer's black room: a large key softbox to the right and in front, a dimmer strip to the
//              left, a softbox overhead, a grey floor; hard-edged reflections for judging the gold.
//
// Both are scaled so that a surface facing up receives an irradiance of luminance 1 (before the exhibit's
// intensity): about a third of the built-in exhibit's key light, room light beside the lamps, not instead of them.
#pragma once

#include <string_view>

#include "core/image/image.h"

namespace urushi {

inline constexpr int kBuiltinRoomWidth = 512;  // a 512×256 panorama: finer than a 256² sphere map resolves

// `name` must be one of builtin_environment_names().
ImageRgbaF make_builtin_room(std::string_view name);

}  // namespace urushi
