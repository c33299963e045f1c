// The exhibit the kiosk shows when it is given no file (issue 5): a makie jewellery box and a tea cup on a
// red urushi tray — the paper's jewellery box (Fig. 1, rendered in Fig. 8) and cup on a tray (Fig. 9). The box
// and the cup carry the built-in makie pattern (black roiro ground, a band of red shu, gold) with the gold
// metallic paint BRDF; the tray is plain red urushi. A warm key light, a cool fill and a warm back light fixed in
// the room (the back light's mirror images show the gloss of the lid and the tray), and a
// dim lamp fixed to the camera, so that the turning piece carries its gold through the highlight and the
// flip-flop shows. exhibits/builtin.json is this exhibit written out (a test keeps the two equal).
#pragma once

#include "core/exhibit/exhibit.h"

namespace urushi {

Exhibit builtin_exhibit();

}  // namespace urushi
