// DrawState → OpenGL 1.3 fixed-function state, on an OSMesa context. The translation is deliberately literal:
// each DrawState field becomes the one GL call that the field's comment in core/raster/state.h names, and
// every piece of state is set on every draw (nothing is left over from a previous draw or from GL's defaults
// by accident). Lights are given with an identity model-view, because DrawState holds their positions in eye
// space already; textures are uploaded level by level from urushi's own chain, so both renderers sample
// bit-identical mipmaps.
#include "tools/llvmpipe/gl_reference.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstring>
#include <glm/gtc/type_ptr.hpp>
#include <string>

namespace urushi::llvmpipe {

struct GlReference::Context {
  OSMesaContext handle = nullptr;
};

namespace {

const char* error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_STACK_OVERFLOW:
      return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW:
      return "GL_STACK_UNDERFLOW";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "unknown GL error";
  }
}

// Collects every pending GL error (GL keeps one flag per kind) into one message.
Status check_gl(const char* where) {
  std::string errors;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
    if (!errors.empty()) errors += ", ";
    errors += error_name(e);
  }
  if (errors.empty()) return {};
  return error_at(std::string("llvmpipe reference: ") + where, errors);
}

GLint gl_filter_min(Filter f) {
  switch (f) {
    case Filter::kNearest:
      return GL_NEAREST;
    case Filter::kLinear:
      return GL_LINEAR;
    case Filter::kLinearMipmapLinear:
      return GL_LINEAR_MIPMAP_LINEAR;
  }
  return GL_LINEAR;
}

GLint gl_filter_mag(Filter f) {
  return f == Filter::kNearest ? GL_NEAREST : GL_LINEAR;
}

GLint gl_wrap(Wrap w) {
  return w == Wrap::kRepeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
}

GLenum gl_depth_func(DepthFunc f) {
  switch (f) {
    case DepthFunc::kLess:
      return GL_LESS;
    case DepthFunc::kLequal:
      return GL_LEQUAL;
    case DepthFunc::kAlways:
      return GL_ALWAYS;
  }
  return GL_LESS;
}

GLenum gl_stencil_func(StencilFunc f) {
  switch (f) {
    case StencilFunc::kNever:
      return GL_NEVER;
    case StencilFunc::kLess:
      return GL_LESS;
    case StencilFunc::kLequal:
      return GL_LEQUAL;
    case StencilFunc::kGreater:
      return GL_GREATER;
    case StencilFunc::kGequal:
      return GL_GEQUAL;
    case StencilFunc::kEqual:
      return GL_EQUAL;
    case StencilFunc::kNotequal:
      return GL_NOTEQUAL;
    case StencilFunc::kAlways:
      return GL_ALWAYS;
  }
  return GL_ALWAYS;
}

GLenum gl_stencil_op(StencilOp op) {
  switch (op) {
    case StencilOp::kKeep:
      return GL_KEEP;
    case StencilOp::kZero:
      return GL_ZERO;
    case StencilOp::kReplace:
      return GL_REPLACE;
    case StencilOp::kIncr:
      return GL_INCR;
    case StencilOp::kDecr:
      return GL_DECR;
    case StencilOp::kInvert:
      return GL_INVERT;
    case StencilOp::kIncrWrap:
      return GL_INCR_WRAP;
    case StencilOp::kDecrWrap:
      return GL_DECR_WRAP;
  }
  return GL_KEEP;
}

void enable(GLenum cap, bool on) {
  on ? glEnable(cap) : glDisable(cap);
}

void set_lighting(const DrawState& s) {
  const Lighting& l = s.lighting;
  enable(GL_LIGHTING, l.enabled);
  glDisable(GL_COLOR_MATERIAL);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, glm::value_ptr(l.model_ambient));
  const glm::vec4 black(0, 0, 0, 1);
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, glm::value_ptr(l.material.ambient));
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, glm::value_ptr(l.material.diffuse));
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, glm::value_ptr(l.material.emission));
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, glm::value_ptr(black));
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 0.0f);

  GLint max_lights = 8;
  glGetIntegerv(GL_MAX_LIGHTS, &max_lights);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();  // positions are in eye space already; GL multiplies them by the current model-view
  for (GLint i = 0; i < max_lights; ++i) {
    const GLenum light = static_cast<GLenum>(GL_LIGHT0 + i);
    if (static_cast<std::size_t>(i) >= l.lights.size()) {
      glDisable(light);
      continue;
    }
    const Light& src = l.lights[static_cast<std::size_t>(i)];
    glEnable(light);
    glLightfv(light, GL_POSITION, glm::value_ptr(src.position));
    glLightfv(light, GL_AMBIENT, glm::value_ptr(src.ambient));
    glLightfv(light, GL_DIFFUSE, glm::value_ptr(src.diffuse));
    glLightfv(light, GL_SPECULAR, glm::value_ptr(black));
    glLightf(light, GL_SPOT_CUTOFF, 180.0f);
    glLightf(light, GL_CONSTANT_ATTENUATION, src.constant_attenuation);
    glLightf(light, GL_LINEAR_ATTENUATION, src.linear_attenuation);
    glLightf(light, GL_QUADRATIC_ATTENUATION, src.quadratic_attenuation);
  }
}

void set_texture_env(TexEnv env) {
  switch (env) {
    case TexEnv::kReplace:
      glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
      return;
    case TexEnv::kModulate:
      glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
      return;
    case TexEnv::kDecal:
      glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_DECAL);
      return;
    case TexEnv::kAdd:
      glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_ADD);
      return;
    case TexEnv::kCombineInterpolate:
      // RGB: Arg0·Arg2 + Arg1·(1 − Arg2) with Arg0 = texture, Arg1 = previous, Arg2 = previous alpha.
      glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
      glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_INTERPOLATE);
      glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_RGB, GL_TEXTURE);
      glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_SRC_COLOR);
      glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_RGB, GL_PREVIOUS);
      glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_RGB, GL_SRC_COLOR);
      glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE2_RGB, GL_PREVIOUS);
      glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND2_RGB, GL_SRC_ALPHA);
      // Alpha: previous alpha passes through.
      glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_REPLACE);
      glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_ALPHA, GL_PREVIOUS);
      glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_ALPHA);
      glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, 1.0f);
      glTexEnvf(GL_TEXTURE_ENV, GL_ALPHA_SCALE, 1.0f);
      return;
  }
}

}  // namespace

Result<std::unique_ptr<GlReference>> GlReference::create(int width, int height, int depth_bits, int stencil_bits) {
  if (depth_bits != 0 && depth_bits != 24 && depth_bits != 32)
    return Error{"llvmpipe reference: depth_bits must be 0, 24 or 32"};
  if (stencil_bits != 0 && stencil_bits != 8) return Error{"llvmpipe reference: stencil_bits must be 0 or 8"};
  std::unique_ptr<GlReference> gl(new GlReference);
  gl->context_ = std::make_unique<Context>();
  gl->context_->handle = OSMesaCreateContextExt(OSMESA_RGBA, depth_bits, stencil_bits, 0, nullptr);
  if (!gl->context_->handle) return Error{"llvmpipe reference: OSMesaCreateContextExt failed"};
  if (Status s = gl->resize(width, height); !s) return s.error();
  GLint units = 0;
  glGetIntegerv(GL_MAX_TEXTURE_UNITS, &units);
  if (units < kMaxTextureUnits)
    return Error{"llvmpipe reference: GL_MAX_TEXTURE_UNITS is " + std::to_string(units) + ", need " +
                 std::to_string(kMaxTextureUnits)};
  if (Status s = check_gl("context creation"); !s) return s.error();
  return gl;
}

GlReference::~GlReference() {
  if (context_ && context_->handle) {
    forget_textures();
    release_framebuffers();
    OSMesaDestroyContext(context_->handle);
  }
}

Status GlReference::make_current() const {
  // OSMesaMakeCurrent takes a non-const buffer; the buffer is ours and lives as long as the context.
  auto* buffer = const_cast<unsigned char*>(buffer_.data());
  if (!OSMesaMakeCurrent(context_->handle, buffer, GL_UNSIGNED_BYTE, width_, height_))
    return Error{"llvmpipe reference: OSMesaMakeCurrent failed"};
  return {};
}

Status GlReference::resize(int width, int height) {
  if (width <= 0 || height <= 0) return Error{"llvmpipe reference: empty viewport"};
  width_ = width;
  height_ = height;
  buffer_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  if (Status s = make_current(); !s) return s;
  OSMesaPixelStore(OSMESA_Y_UP, 1);  // the default, stated: buffer row 0 is the bottom row, as in GL
  glViewport(0, 0, width, height);
  return check_gl("resize");
}

std::string GlReference::renderer() const {
  if (!make_current()) return "?";
  auto text = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return text(GL_RENDERER) + ", " + text(GL_VERSION);
}

Status GlReference::upload(const Texture& texture) {
  if (textures_.count(&texture)) return {};
  if (texture.empty()) return Error{"llvmpipe reference: empty texture"};
  if (Status s = make_current(); !s) return s;
  GLuint name = 0;
  glGenTextures(1, &name);
  glBindTexture(GL_TEXTURE_2D, name);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexParameteri(GL_TEXTURE_2D, GL_GENERATE_MIPMAP, GL_FALSE);
  for (int i = 0; i < texture.level_count(); ++i) {
    const Texture::Level& level = texture.level(i);
    // Level rows run bottom-up with 8-bit texels packed r-in-the-low-byte: in memory, exactly GL_RGBA bytes.
    // A depth texture is urushi's own depth map uploaded as GL_DEPTH_COMPONENT32F, the same float bits: the
    // comparison is measured on the same depths (the depth-only draw that made them is the depth test's own
    // conformance).
    if (texture.format() == Texture::Format::kDepth)
      glTexImage2D(GL_TEXTURE_2D, i, GL_DEPTH_COMPONENT32F, level.width, level.height, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                   level.depth.data());
    else if (texture.format() == Texture::Format::kRgba8)
      glTexImage2D(GL_TEXTURE_2D, i, GL_RGBA8, level.width, level.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   level.texels8.data());
    else
      glTexImage2D(GL_TEXTURE_2D, i, GL_RGBA32F_ARB, level.width, level.height, 0, GL_RGBA, GL_FLOAT,
                   level.texelsf.data());
  }
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, texture.level_count() - 1);
  textures_[&texture] = name;
  return check_gl("texture upload");
}

void GlReference::forget_textures() {
  if (!textures_.empty() && make_current()) {
    for (const auto& [texture, name] : textures_) glDeleteTextures(1, &name);
  }
  textures_.clear();
}

void GlReference::release_framebuffers() {
  if (!fbo_samples_ || !make_current()) return;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  const GLuint fbos[] = {ms_fbo_, resolve_fbo_}, renderbuffers[] = {ms_colour_, ms_depth_, resolve_colour_};
  glDeleteFramebuffers(2, fbos);
  glDeleteRenderbuffers(3, renderbuffers);
  fbo_samples_ = 0;
}

Status GlReference::bind_multisampled(int samples) {
  if (fbo_samples_ != samples || fbo_width_ != width_ || fbo_height_ != height_) {
    release_framebuffers();
    glGenFramebuffers(1, &ms_fbo_);
    glGenFramebuffers(1, &resolve_fbo_);
    glGenRenderbuffers(1, &ms_colour_);
    glGenRenderbuffers(1, &ms_depth_);
    glGenRenderbuffers(1, &resolve_colour_);
    glBindRenderbuffer(GL_RENDERBUFFER, ms_colour_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width_, height_);
    glBindRenderbuffer(GL_RENDERBUFFER, ms_depth_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, width_, height_);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_, height_);
    glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms_colour_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, ms_depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Error{"llvmpipe reference: the " + std::to_string(samples) + "-sample framebuffer is incomplete"};
    GLint got = 0;
    glGetIntegerv(GL_SAMPLES, &got);
    if (got != samples)
      return Error{"llvmpipe reference: asked for " + std::to_string(samples) + " samples, got " + std::to_string(got)};
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_colour_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Error{"llvmpipe reference: the resolve framebuffer is incomplete"};
    fbo_samples_ = samples;
    fbo_width_ = width_;
    fbo_height_ = height_;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo_);
  glEnable(GL_MULTISAMPLE);
  return check_gl("multisampled framebuffer");
}

Status GlReference::draw(const VertexArrays& v, const DrawState& s, const RgbaF& clear, int samples) {
  return draw_sequence({&v, 1}, {&s, 1}, clear, samples);
}

Status GlReference::draw_sequence(std::span<const VertexArrays> vertices, std::span<const DrawState> states,
                                  const RgbaF& clear, int samples) {
  if (vertices.size() != states.size()) return Error{"llvmpipe reference: one state per draw"};
  if (Status st = make_current(); !st) return st;
  read_resolved_ = false;
  if (samples > 1) {
    if (Status st = bind_multisampled(samples); !st) return st;
  } else {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  glDisable(GL_SCISSOR_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);  // glClear obeys the masks
  glDepthMask(GL_TRUE);
  glStencilMask(0xff);
  glClearColor(clear.r, clear.g, clear.b, clear.a);
  glClearDepth(1.0);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (Status st = draw_one(vertices[i], states[i]); !st) return st;
  if (samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, ms_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    read_resolved_ = true;
  }
  glFinish();
  return check_gl("draw");
}

Status GlReference::draw_one(const VertexArrays& v, const DrawState& s) {
  for (const TextureUnit& unit : s.units)
    if (unit.texture)
      if (Status st = upload(*unit.texture); !st) return st;

  glDisable(GL_DITHER);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_ALPHA_TEST);
  glDisable(GL_FOG);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glShadeModel(GL_SMOOTH);

  // Vertex stage.
  set_lighting(s);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixf(glm::value_ptr(s.projection));
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();  // DrawState's clip plane is in eye coordinates already
  const GLdouble plane[4] = {s.clip_plane.x, s.clip_plane.y, s.clip_plane.z, s.clip_plane.w};
  glClipPlane(GL_CLIP_PLANE0, plane);
  enable(GL_CLIP_PLANE0, s.clip_plane_enabled);
  glLoadMatrixf(glm::value_ptr(s.model_view));
  enable(GL_NORMALIZE, s.normalize);
  glDisable(GL_RESCALE_NORMAL);
  glClampColor(GL_CLAMP_VERTEX_COLOR, s.clamp_vertex_colour ? GL_TRUE : GL_FALSE);
  glDepthRange(0.0, 1.0);

  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, v.positions.data());
  if (!v.normals.empty()) {
    glEnableClientState(GL_NORMAL_ARRAY);
    glNormalPointer(GL_FLOAT, 0, v.normals.data());
  } else {
    glDisableClientState(GL_NORMAL_ARRAY);
    glNormal3f(0.0f, 0.0f, 1.0f);
  }
  if (!v.colours.empty()) {
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(4, GL_FLOAT, 0, v.colours.data());
  } else {
    glDisableClientState(GL_COLOR_ARRAY);
    glColor4fv(glm::value_ptr(s.colour));
  }

  // Texture units.
  for (int u = 0; u < kMaxTextureUnits; ++u) {
    const TextureUnit& unit = s.units[static_cast<std::size_t>(u)];
    const GLenum gl_unit = static_cast<GLenum>(GL_TEXTURE0 + u);
    glActiveTexture(gl_unit);
    glClientActiveTexture(gl_unit);
    glMatrixMode(GL_TEXTURE);
    glLoadIdentity();
    if (!unit.texture) {
      glDisable(GL_TEXTURE_2D);
      glDisable(GL_TEXTURE_GEN_S);
      glDisable(GL_TEXTURE_GEN_T);
      glDisable(GL_TEXTURE_GEN_R);
      glDisable(GL_TEXTURE_GEN_Q);
      glDisableClientState(GL_TEXTURE_COORD_ARRAY);
      continue;
    }
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, textures_.at(unit.texture));
    const bool depth = unit.texture->format() == Texture::Format::kDepth;
    // A depth texture has no mip chain: urushi's trilinear reads its level 0 linearly, GL's would be incomplete.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                    depth && unit.filter == Filter::kLinearMipmapLinear ? GL_LINEAR : gl_filter_min(unit.filter));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, gl_filter_mag(unit.filter));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, gl_wrap(unit.wrap_s));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, gl_wrap(unit.wrap_t));
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT, static_cast<GLfloat>(unit.max_anisotropy));
    if (depth) {
      glTexParameteri(GL_TEXTURE_2D, GL_DEPTH_TEXTURE_MODE, GL_LUMINANCE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE,
                      unit.compare == ShadowCompare::kNone ? GL_NONE : GL_COMPARE_R_TO_TEXTURE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC,
                      unit.compare == ShadowCompare::kGequal ? GL_GEQUAL : GL_LEQUAL);
    }
    set_texture_env(unit.env);
    const GLenum coords[4] = {GL_S, GL_T, GL_R, GL_Q};
    const GLenum gens[4] = {GL_TEXTURE_GEN_S, GL_TEXTURE_GEN_T, GL_TEXTURE_GEN_R, GL_TEXTURE_GEN_Q};
    glDisable(GL_TEXTURE_GEN_R);
    glDisable(GL_TEXTURE_GEN_Q);
    if (unit.texgen == TexGen::kEyeLinear) {
      // The planes are in eye space already: given with an identity model-view, GL keeps them as they are.
      glMatrixMode(GL_MODELVIEW);
      glPushMatrix();
      glLoadIdentity();
      for (int c = 0; c < 4; ++c) {
        glTexGeni(coords[c], GL_TEXTURE_GEN_MODE, GL_EYE_LINEAR);
        glTexGenfv(coords[c], GL_EYE_PLANE, glm::value_ptr(unit.eye_planes[static_cast<std::size_t>(c)]));
        glEnable(gens[c]);
      }
      glPopMatrix();
      glMatrixMode(GL_TEXTURE);
      glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    } else if (unit.texgen == TexGen::kSphereMap) {
      glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_SPHERE_MAP);
      glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, GL_SPHERE_MAP);
      glEnable(GL_TEXTURE_GEN_S);
      glEnable(GL_TEXTURE_GEN_T);
      glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    } else {
      glDisable(GL_TEXTURE_GEN_S);
      glDisable(GL_TEXTURE_GEN_T);
      if (!v.uvs.empty()) {
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(2, GL_FLOAT, 0, v.uvs.data());
      } else {
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
        glMultiTexCoord4f(gl_unit, 0.0f, 0.0f, 0.0f, 1.0f);
      }
    }
  }
  glActiveTexture(GL_TEXTURE0);
  glClientActiveTexture(GL_TEXTURE0);
  glMatrixMode(GL_MODELVIEW);

  // Fragment operations.
  if (s.cull == CullFace::kNone) {
    glDisable(GL_CULL_FACE);
  } else {
    glEnable(GL_CULL_FACE);
    glCullFace(s.cull == CullFace::kBack ? GL_BACK : GL_FRONT);
  }
  glFrontFace(s.front_ccw ? GL_CCW : GL_CW);
  enable(GL_DEPTH_TEST, s.depth_test);
  glDepthFunc(gl_depth_func(s.depth_func));
  glDepthMask(s.depth_write ? GL_TRUE : GL_FALSE);
  const GLboolean colour = s.colour_write ? GL_TRUE : GL_FALSE;
  glColorMask(colour, colour, colour, colour);
  switch (s.blend) {
    case Blend::kOff:
      glDisable(GL_BLEND);
      break;
    case Blend::kAdditive:
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE);
      break;
    case Blend::kAlpha:
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      break;
  }
  glBlendEquation(GL_FUNC_ADD);
  // glStencilFunc, glStencilOp and glStencilMask set front and back alike, as StencilState means them.
  const StencilState& stencil = s.stencil;
  enable(GL_STENCIL_TEST, stencil.enabled);
  glStencilFunc(gl_stencil_func(stencil.func), stencil.ref, stencil.value_mask);
  glStencilOp(gl_stencil_op(stencil.fail), gl_stencil_op(stencil.depth_fail), gl_stencil_op(stencil.pass));
  glStencilMask(stencil.write_mask);
  if (Status st = check_gl("state"); !st) return st;

  if (!v.triangles.empty() && !v.positions.empty())
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(v.triangles.size() * 3), GL_UNSIGNED_INT, v.triangles.data());
  return check_gl("draw");
}

ImageRgba8 GlReference::read_image() const {
  ImageRgba8 image(width_, height_);
  if (!make_current()) return image;
  std::vector<unsigned char> rows(buffer_.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, read_resolved_ ? resolve_fbo_ : 0);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t stride = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)  // GL row y is picture row height − 1 − y
    std::memcpy(image.row(height_ - 1 - y).data(), rows.data() + static_cast<std::size_t>(y) * stride, stride);
  return image;
}

Result<ImageRgba8> render_with_llvmpipe(const VertexArrays& vertices, const DrawState& state, int width, int height,
                                        const RgbaF& clear) {
  auto gl = GlReference::create(width, height);
  if (!gl) return gl.error();
  if (Status s = (*gl)->draw(vertices, state, clear); !s) return s.error();
  return (*gl)->read_image();
}

}  // namespace urushi::llvmpipe
