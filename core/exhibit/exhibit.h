// An exhibit: everything a museum sets about one kiosk — the lacquer piece (one or more meshes, each with its
// makie texture and metal BRDF, paper §4.1–4.2), the clear urushi coat (§2.3), lights, camera, picture,
// captions, the attract behaviour's timings and the kiosk itself — as plain values. Every member has a
// default here, in one place (STYLE: a curator's numbers are named constants, never buried in code), and
// docs/exhibit.md documents each with its key, range and meaning; the parser (parse.h) fills an Exhibit from
// a JSON file and checks the ranges written beside each member below.
//
// Units: metres, degrees, seconds. Colours are linear RGB (the file may give them as sRGB "#rrggbb").
// Paths are resolved against the exhibit file's folder by the parser, so an Exhibit's paths are usable as is.
#pragma once

#include <filesystem>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

namespace urushi {

inline constexpr const char* kExhibitFormat = "urushi-exhibit 1";

// The size the renderer draws the built-in procedural makie pattern at (texture "builtin"); the memory
// budget check counts it like a file of this size.
inline constexpr int kBuiltinMakieTextureSize = 1024;

// The largest texture side the rasterizer accepts (core/raster's Texture::kMaxSize, which core/exhibit does
// not link): a larger file is refused when the exhibit is read, not when the kiosk first draws it.
inline constexpr int kMaxTextureSide = 16384;

// Fixed-function OpenGL's eight lights, which is what the per-vertex lighting and the sphere maps are built for.
inline constexpr int kMaxLights = 8;

// Where a piece sits in the room (the exhibit's world space, +y up, the viewer's home side is +z):
// model = translate(position) · Rz · Ry · Rx · scale, i.e. scaled, then turned about x, then y, then z.
struct Placement {
  glm::vec3 position{0.0f};      // metres, each |coordinate| <= 100
  glm::vec3 rotation_deg{0.0f};  // degrees about x, y, z, each in [-360, 360]
  glm::vec3 scale{1.0f};         // each in [1e-4, 1e4]; a number in the file means the same on all axes
  bool operator==(const Placement&) const = default;
};

glm::mat4 placement_matrix(const Placement& placement);

// The texture of a piece (paper §4.2: RGB = coloured urushi, alpha = metal coverage p).
enum class TextureKind {
  kBuiltin,  // "builtin": the procedural makie pattern the renderer draws (kBuiltinMakieTextureSize²)
  kFile,     // a PNG or JPEG file
  kNone,     // "none": plain coloured urushi of Piece::urushi, no metal
};

struct Piece {
  std::string name;  // for messages and the overlay; default "piece N" (1-based)
  // Exactly one of shape and mesh: a built-in shape name (exhibit_shape_names()) or an OBJ file.
  std::string shape;
  std::filesystem::path mesh;
  Placement placement;
  TextureKind texture = TextureKind::kBuiltin;
  std::filesystem::path texture_file;        // for kFile
  glm::vec3 urushi{0.010f, 0.009f, 0.008f};  // linear RGB in [0, 1]; the colour of a kNone piece (roiro black)
  // Handed to load_brdf (core/brdf): a preset name as is, or a table or MERL file (path resolved).
  std::string brdf = "gold-metallic-paint";
  // A nashiji coat over the piece's UV map (paper §2.2, §5; docs/nashiji_file.md), besides or instead of the
  // makie texture: a coat file (path resolved), or the description written inline in the exhibit, kept as its
  // JSON text. Neither: no nashiji. core/nashiji (exhibit_nashiji.h) reads the coat and traces the piece; the
  // rasterized kiosk draws the piece with its makie texture as before.
  std::filesystem::path nashiji_file;
  std::string nashiji_inline;
  // A flat coated piece (the tray) that mirrors the pieces standing on it in its largest flat face looking up
  // (issue 21; core/geometry/flat_region.h). Loading refuses it on a piece without one.
  bool mirror = false;
  bool has_nashiji() const { return !nashiji_file.empty() || !nashiji_inline.empty(); }
  bool operator==(const Piece&) const = default;
};

// The clear urushi over everything (§2.3, §4.1: "Lambertian plus the Fresnel reflection from the outer
// pigment-free layer"): reflectance F(θ) by Schlick's approximation from the index of refraction, times
// strength, reflecting the second (mirror) sphere map. tint is the coat's transmittance, applied to what lies
// beneath (the residual texture and the metal): the "transparent and yellowish" top varnish.
struct Coat {
  float ior = 1.5f;       // [1, 3]; 1.5 gives F(0) = 4 %, the usual value for lacquer and varnish
  float strength = 1.0f;  // [0, 1]; 0 turns the coat's reflection off
  glm::vec3 tint{1.0f};   // linear RGB in [0, 1]
  bool operator==(const Coat&) const = default;
};

struct ExhibitLight {
  enum class Kind { kDirectional, kPoint };
  enum class Frame { kRoom, kCamera };  // fixed in the room (turns with nothing) or to the camera (head lamp)
  Kind kind = Kind::kDirectional;
  Frame frame = Frame::kRoom;
  glm::vec3 direction{0.0f, 1.0f, 1.0f};  // directional: towards the light, non-zero, need not be unit length
  glm::vec3 position{0.0f, 2.0f, 2.0f};   // point: metres, in the light's frame, |coordinate| <= 1000
  glm::vec3 colour{1.0f};                 // linear RGB in [0, 1]
  float intensity = 1.0f;                 // (0, 1000]: irradiance on a surface facing the light, before falloff
  glm::vec3 falloff{1.0f, 0.0f, 0.0f};    // point: E = intensity · colour / (kc + kl·d + kq·d²), each >= 0, kc > 0
  bool operator==(const ExhibitLight&) const = default;
};

// The camera orbits `target`; yaw turns about +y (0 = looking from +z towards -z), pitch raises the eye
// above the target's horizon. The orbit and zoom limits bound what a visitor can reach.
struct Camera {
  float fov_deg = 30.0f;                      // vertical field of view, [5, 120]
  glm::vec3 target{0.0f, 0.04f, 0.0f};        // metres
  float home_yaw_deg = 0.0f;                  // in the yaw limits
  float home_pitch_deg = 25.0f;               // in the pitch limits
  float home_distance = 0.65f;                // metres from the target, in the distance limits
  glm::vec2 yaw_limits_deg{-180.0f, 180.0f};  // within [-180, 180]; the full circle means no limit (it wraps)
  glm::vec2 pitch_limits_deg{-10.0f, 75.0f};  // within [-89, 89]
  glm::vec2 distance_limits{0.3f, 1.5f};      // the zoom limits, metres, within [0.01, 100]
  bool operator==(const Camera&) const = default;
};

enum class ToneMapping { kAces, kReinhard, kNone };

// The attract mode and its return (issue 5): a slow turntable until someone touches the screen; after the last
// input, the spin resumes from the current pose after resume_delay, easing up to speed over spin_ramp; after
// idle_timeout the piece goes home over return_duration and attract starts again.
struct Attract {
  float turntable_speed_deg_s = 5.6f;  // [-90, 90]; negative turns the other way, 0 stands still
  float resume_delay_s = 3.0f;         // [0, 600]
  float spin_ramp_s = 1.0f;            // [0, 30]
  float idle_timeout_s = 90.0f;        // [1, 3600], and more than resume_delay
  float return_duration_s = 2.5f;      // [0, 30]
  bool operator==(const Attract&) const = default;
};

// The operator's way out of the locked-down kiosk. The key is a lowercase letter or digit, or one of
// "escape", "f1" … "f12".
struct KeyChord {
  bool control = true, alt = true, shift = true, super = false;
  std::string key = "q";
  bool operator==(const KeyChord&) const = default;
};

struct Kiosk {
  glm::ivec2 frame_size{1280, 720};  // pixels, width in [64, 7680], height in [64, 4320]
  bool fullscreen = true;
  bool frame_time_overlay = false;
  int texture_budget_mb = 256;  // [1, 16384]: all textures together, with their mip chains
  KeyChord quit;                // default ctrl+alt+shift+q
  bool operator==(const Kiosk&) const = default;
};

// How close to the ray-traced truth the kiosk draws (issue 21; docs/exhibit.md "Quality"). `level` names a preset
// of the features below; keys given beside it override the preset's. The features are the top of the governor's
// ladder: a kiosk that cannot hold target_fps steps them down one by one (core/render/quality_governor.h) when
// `adaptive`, and back up when it can. Each feature's member is mapped onto core/render's RenderQuality by
// ExhibitScene::look().
enum class QualityLevel { kLow, kMedium, kHigh };

struct Quality {
  QualityLevel level = QualityLevel::kHigh;
  int samples = 4;                 // 1 or 4: multisampled anti-aliasing
  int anisotropy = 16;             // 1, 2, 4, 8 or 16: the makie texture's anisotropic filtering
  bool shadows = true;             // the lamps' shadow maps (docs/fidelity.md, "Shadows")
  int shadow_map_size = 512;       // 512, 1024, 2048 or 4096 texels a side
  bool coat_transmittance = true;  // the urushi's diffuse light through the coat, T(θi)·T(θo)
  float target_fps = 60;           // [10, 240]: the frame rate the governor holds
  bool adaptive = true;            // the governor on; off, the kiosk draws at this quality whatever it costs
  bool shadow_every_light = true;  // "shadow_lights": "key" (false) or "every" (core/render/shadow_mask.h)
  // [0, 0.5]: with "every", lamps with less of the lamps' radiance cast none (core/render's kShadowMinShare)
  float shadow_min_share = 0.09f;
  bool reflections = true;  // a mirror piece mirrors the others (core/render/planar_reflection.h)
  bool operator==(const Quality&) const = default;
};

// A level's features (its target_fps and adaptive are Quality's defaults).
Quality quality_preset(QualityLevel level);
// `level`'s features with q's target_fps and adaptive: a command line's level in place of the exhibit's.
Quality at_level(const Quality& q, QualityLevel level);
// "low", "medium", "high"; and back (nullopt for any other word).
const char* quality_level_name(QualityLevel level);
std::optional<QualityLevel> quality_level_named(const std::string& name);

// The room's light: an equirectangular HDR picture of the gallery around the piece (issue 21, item 5).
struct Environment {
  std::filesystem::path file;  // empty: none; "gallery" or "studio": core/room's built-ins; else an OpenEXR file
  float rotation_deg = 0.0f;   // about the room's +y
  float intensity = 1.0f;
  bool operator==(const Environment&) const = default;
};

struct Exhibit {
  std::filesystem::path source;  // the file it was read from; empty for builtin_exhibit()
  std::string title;             // at most 200 bytes, one line
  std::string caption;           // at most 2000 bytes; may hold line breaks
  std::vector<Piece> pieces;     // one to 64
  Coat coat;
  std::vector<ExhibitLight> lights;  // one to kMaxLights; default_lights() when the file has none
  Camera camera;
  glm::vec3 background{0.004f, 0.004f, 0.005f};  // linear RGB in [0, 1]
  float exposure_ev = 0.0f;                      // [-10, 10]: radiance × 2^EV before tone mapping
  ToneMapping tone_mapping = ToneMapping::kAces;
  Attract attract;
  Kiosk kiosk;
  Quality quality;
  Environment environment;
  bool operator==(const Exhibit&) const = default;
};

// A warm key light above and to the right of the viewer and a cool fill from the left, both fixed in the room,
// so that a turning piece sweeps its gold through the highlight and the flip-flop shows.
std::vector<ExhibitLight> default_lights();

// Built-in shape names: core/geometry's ("bowl", "box", "tray", "sphere", "quad") and, for exhibits, the
// box's two parts "box-body" and "box-lid", a tea "cup" and a "natsume" (the lathe-turned tea caddy nashiji
// is classically sprinkled over).
const std::vector<std::string>& exhibit_shape_names();

}  // namespace urushi
