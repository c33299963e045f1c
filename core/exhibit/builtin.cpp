#include "core/exhibit/builtin.h"

#include "core/image/colour.h"

namespace urushi {
namespace {

// Colours are chosen as 8-bit sRGB, as a curator would pick them, so the JSON shows them as "#rrggbb".
glm::vec3 srgb(unsigned code) {
  return {srgb8_to_linear(static_cast<std::uint8_t>(code >> 16)), srgb8_to_linear(static_cast<std::uint8_t>(code >> 8)),
          srgb8_to_linear(static_cast<std::uint8_t>(code))};
}

}  // namespace

Exhibit builtin_exhibit() {
  Exhibit e;
  e.title = "Makie jewellery box and cup on a tray";
  e.caption =
      "Gold powder sprinkled into black and red urushi lacquer (makie). Turn the piece or move the light:\n"
      "the gold changes colour with the angle (flip-flop). After Durikovic, Kolchin & Ershov,\n"
      "Rendering of Japanese Lacquer Ware, Eurographics 2002.";

  // The tray's floor is 5 mm thick (TrayShape), so the others stand at y = 0.005.
  Piece tray;
  tray.name = "tray";
  tray.shape = "tray";
  tray.texture = TextureKind::kNone;
  tray.urushi = srgb(0x8c2318);  // shu (vermilion) urushi
  tray.mirror = true;            // its polished floor mirrors the box and the cup, as the truth shows it
  Piece box;
  box.name = "jewellery box";
  box.shape = "box";
  box.placement.position = {-0.07f, 0.005f, -0.01f};
  box.placement.rotation_deg = {0.0f, 12.0f, 0.0f};
  Piece cup;
  cup.name = "cup";
  cup.shape = "cup";
  cup.placement.position = {0.095f, 0.005f, 0.02f};
  cup.placement.rotation_deg = {0.0f, -30.0f, 0.0f};
  e.pieces = {tray, box, cup};

  ExhibitLight lamp;
  lamp.kind = ExhibitLight::Kind::kPoint;
  lamp.frame = ExhibitLight::Frame::kCamera;
  lamp.position = {-0.4f, 0.5f, 1.5f};
  lamp.colour = srgb(0xffffff);
  lamp.intensity = 0.4f;
  // A warm light from above and behind the pieces: its mirror images on the box's lid and on the tray are
  // what show the urushi's gloss and carry the gold's highlight across the lid as the piece turns.
  ExhibitLight back;
  back.direction = {0.1f, 0.8f, -0.7f};
  back.colour = srgb(0xfff4e0);
  back.intensity = 2.0f;
  e.lights = default_lights();
  e.lights.push_back(back);
  e.lights.push_back(lamp);
  e.exposure_ev = 0.5f;

  e.camera.target = {0.0f, 0.045f, 0.0f};
  e.camera.home_pitch_deg = 28.0f;
  e.camera.home_distance = 0.6f;
  e.camera.distance_limits = {0.3f, 1.2f};
  e.background = srgb(0x0c0b0a);
  return e;
}

}  // namespace urushi
