// The fixed-function state of one draw, as OpenGL 1.3 names it. A DrawState is plain data: the kiosk and the
// command-line tools fill one in, and Rasterizer::draw() reads it. Defaults are OpenGL's initial state where GL
// has one (lighting off, white current colour, depth test off, LESS, no blending, CCW front faces).
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace urushi {

class Texture;

inline constexpr int kMaxTextureUnits = 4;  // the kiosk uses three: residual, metal sphere map, lacquer coat

// glLight with GL_POSITION already in eye space (GL multiplies it by the model-view at glLight time; callers
// do the same). position.w == 0 makes a directional light shining from direction position.xyz; otherwise it
// is a point light at position.xyz / position.w.
struct Light {
  glm::vec4 position{0, 0, 1, 0};
  glm::vec4 ambient{0, 0, 0, 1};
  glm::vec4 diffuse{1, 1, 1, 1};
  float constant_attenuation = 1;  // point lights only (w != 0)
  float linear_attenuation = 0;
  float quadratic_attenuation = 0;
};

struct Material {  // front-face material; no specular term (the metal comes from the sphere map)
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1};
  glm::vec4 diffuse{0.8f, 0.8f, 0.8f, 1};
  glm::vec4 emission{0, 0, 0, 1};
};

struct Lighting {
  bool enabled = false;
  glm::vec4 model_ambient{0.2f, 0.2f, 0.2f, 1};  // GL_LIGHT_MODEL_AMBIENT
  Material material;
  std::vector<Light> lights;
};

enum class TexGen : std::uint8_t {
  kNone,       // the mesh's UVs
  kSphereMap,  // GL_SPHERE_MAP from the eye-space position and normal, per vertex
  kEyeLinear,  // GL_EYE_LINEAR on S, T, R and Q (TextureUnit::eye_planes); s/q, t/q, r/q per fragment
};

// ARB_shadow's GL_TEXTURE_COMPARE_MODE and GL_TEXTURE_COMPARE_FUNC for a depth texture: kNone returns the depth,
// the others 1 where r/q FUNC depth holds and 0 elsewhere, as luminance (GL_DEPTH_TEXTURE_MODE's default);
// docs/fixed_function.md §18.
enum class ShadowCompare : std::uint8_t { kNone, kLequal, kGequal };

enum class Wrap : std::uint8_t { kRepeat, kClampToEdge };

enum class Filter : std::uint8_t {
  kNearest,            // GL_NEAREST for min and mag
  kLinear,             // GL_LINEAR for min and mag (bilinear, level 0)
  kLinearMipmapLinear  // GL_LINEAR_MIPMAP_LINEAR min, GL_LINEAR mag (trilinear)
};

// Texture environment functions. kCombineInterpolate is GL_COMBINE with GL_INTERPOLATE for RGB and alpha,
// Arg0 = this unit's texture, Arg1 = GL_PREVIOUS, Arg2 = GL_PREVIOUS alpha: the makie blend
// a·sphere + (1−a)·residual of paper §4.3, where a is the residual texture's alpha (metal coverage p, Eq. 4).
// With kCombineInterpolate the RGB is interpolated and the alpha passes PREVIOUS through.
enum class TexEnv : std::uint8_t { kReplace, kModulate, kDecal, kAdd, kCombineInterpolate };

struct TextureUnit {
  const Texture* texture = nullptr;  // nullptr: unit disabled
  TexEnv env = TexEnv::kModulate;
  TexGen texgen = TexGen::kNone;
  Filter filter = Filter::kLinear;
  Wrap wrap_s = Wrap::kRepeat;
  Wrap wrap_t = Wrap::kRepeat;
  // glTexGen(GL_EYE_PLANE) for S, T, R, Q, already in eye space (GL multiplies the plane by the inverse
  // model-view at glTexGen time; callers do the same, as for lights). At most one unit per draw may use them.
  std::array<glm::vec4, 4> eye_planes{glm::vec4(1, 0, 0, 0), glm::vec4(0, 1, 0, 0), glm::vec4(0), glm::vec4(0)};
  ShadowCompare compare = ShadowCompare::kNone;  // depth textures only
  // GL_TEXTURE_MAX_ANISOTROPY_EXT, 1…16; 1 (GL's default) is the filter above, bit for bit. Above 1 llvmpipe's
  // elliptical filter replaces it (docs/fixed_function.md §19), and llvmpipe makes every value above 1 alike.
  int max_anisotropy = 1;
};

enum class CullFace : std::uint8_t { kNone, kBack, kFront };
enum class DepthFunc : std::uint8_t { kLess, kLequal, kAlways };

// glStencilFunc's comparisons: the fragment passes when (ref & value_mask) FUNC (stencil & value_mask).
enum class StencilFunc : std::uint8_t { kNever, kLess, kLequal, kGreater, kGequal, kEqual, kNotequal, kAlways };
// glStencilOp's actions: kIncr and kDecr saturate at 255 and 0, the _WRAP forms wrap around (GL 1.4 /
// EXT_stencil_wrap), kInvert flips every bit; the result is written under write_mask.
enum class StencilOp : std::uint8_t { kKeep, kZero, kReplace, kIncr, kDecr, kInvert, kIncrWrap, kDecrWrap };

// glStencilFunc / glStencilOp / glStencilMask, front and back faces alike, on an 8-bit stencil buffer
// (docs/fixed_function.md §21). The test runs before the depth test; `fail` is taken where the stencil test
// fails, `depth_fail` where it passes and the depth test fails, `pass` where both pass (or the depth test is off).
struct StencilState {
  bool enabled = false;  // GL_STENCIL_TEST
  StencilFunc func = StencilFunc::kAlways;
  std::uint8_t ref = 0;
  std::uint8_t value_mask = 0xff;  // glStencilFunc's mask
  std::uint8_t write_mask = 0xff;  // glStencilMask
  StencilOp fail = StencilOp::kKeep, depth_fail = StencilOp::kKeep, pass = StencilOp::kKeep;
};

enum class Blend : std::uint8_t {
  kOff,
  kAdditive,  // ONE, ONE: sphere maps add light by light (paper §3.3)
  kAlpha,     // SRC_ALPHA, ONE_MINUS_SRC_ALPHA
};

struct DrawState {
  glm::mat4 model_view{1.0f};
  glm::mat4 projection{1.0f};
  bool normalize = false;           // GL_NORMALIZE
  glm::vec4 colour{1, 1, 1, 1};     // glColor, used when lighting is off
  bool clamp_vertex_colour = true;  // GL_CLAMP_VERTEX_COLOR; off lets HDR colours reach a float target
  Lighting lighting;
  std::array<TextureUnit, kMaxTextureUnits> units{};
  CullFace cull = CullFace::kNone;
  bool front_ccw = true;  // glFrontFace(GL_CCW)
  bool depth_test = false;
  DepthFunc depth_func = DepthFunc::kLess;
  bool depth_write = true;
  bool colour_write = true;  // glColorMask: off for a depth-only draw (a shadow map), which then shades nothing
  Blend blend = Blend::kOff;
  // GL_CLIP_PLANE0 (glClipPlane, docs/fixed_function.md §20): the plane (a, b, c, d) in eye coordinates, as GL
  // stores it after the model-view current at the call; geometry is kept where a·x + b·y + c·z + d·w ≥ 0.
  bool clip_plane_enabled = false;
  glm::vec4 clip_plane{0.0f};
  StencilState stencil;
};

}  // namespace urushi
