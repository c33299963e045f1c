// The reference renderer: a urushi draw (VertexArrays + DrawState) replayed through OpenGL 1.3's
// fixed-function pipeline on Mesa's llvmpipe, offscreen through OSMesa. Every field of DrawState is
// translated into the GL state it names (matrices, GL_NORMALIZE, lights in eye space, material, texture units
// with every level of urushi's own mip chain, filters, wraps, sphere-map texgen, texture environments,
// culling, depth, blending), so that any difference between the two pictures is a difference between the
// rasterizers, not between the inputs. Development and benchmark use only: nothing in urushi proper links
// this.
//
// One GlReference owns one OSMesa context with an RGBA8 colour buffer, a depth buffer and an 8-bit stencil. It keeps
// the textures it has uploaded, keyed by the address of the urushi Texture, so that a benchmark can draw the same scene
// repeatedly without re-uploading; call forget_textures() before those Textures are destroyed. llvmpipe reads
// LP_NUM_THREADS (and GALLIUM_DRIVER) once per process, when the first context is created.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/raster/state.h"
#include "core/raster/texture.h"
#include "core/raster/vertex_stage.h"

namespace urushi::llvmpipe {

class GlReference {
 public:
  // A width×height context; depth_bits is 24 (Z24), 32, or 0 for none. Note that llvmpipe clips triangles
  // against the viewport's x/y planes whenever a depth buffer is bound, and uses a guard band (its "linear"
  // path) only without one, so the two settings can give different pictures of the same draw.
  // stencil_bits is 8 or 0 for none.
  static Result<std::unique_ptr<GlReference>> create(int width, int height, int depth_bits = 24, int stencil_bits = 8);
  ~GlReference();
  GlReference(const GlReference&) = delete;
  GlReference& operator=(const GlReference&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  Status resize(int width, int height);

  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Compatibility Profile)
  // Mesa 22.3.6".
  std::string renderer() const;

  // Uploads every level of `texture` unless it is resident already. draw() calls this for the units it uses.
  Status upload(const Texture& texture);
  void forget_textures();

  // glClear to `clear` (depth to 1), the draw with glDrawElements, then glFinish: on return the picture is
  // complete. GL errors come back as an Error. With `samples` > 1 (ARB_multisample), the draw goes to a
  // framebuffer object of glRenderbufferStorageMultisample colour (RGBA8) and depth, which glBlitFramebuffer
  // then resolves into a single-sample RGBA8 one, the picture read_image() reads; its depth is always 24 bits.
  // The stencil (when there is one) is cleared to 0 and, multisampled, is a GL_DEPTH24_STENCIL8 renderbuffer.
  Status draw(const VertexArrays& vertices, const DrawState& state, const RgbaF& clear, int samples = 1);
  // The same for several draws in order (vertices[i] with states[i]) after one clear, resolved once at the end:
  // a scene with stencil passes or a reflection.
  Status draw_sequence(std::span<const VertexArrays> vertices, std::span<const DrawState> states, const RgbaF& clear,
                       int samples = 1);

  // The colour buffer as a top-down picture (GL's rows run bottom-up; they are flipped here, once).
  ImageRgba8 read_image() const;

 private:
  GlReference() = default;
  Status make_current() const;
  Status bind_multisampled(int samples);
  Status draw_one(const VertexArrays& vertices,
                  const DrawState& state);  // the state, then glDrawElements  // makes the framebuffer objects for this
                                            // size and count if needed
  void release_framebuffers();

  struct Context;
  std::unique_ptr<Context> context_;
  int width_ = 0, height_ = 0;
  std::vector<unsigned char> buffer_;  // the OSMesa colour buffer, bottom-up rows of RGBA8
  std::unordered_map<const Texture*, unsigned> textures_;
  // The multisampled framebuffer object, its renderbuffers (colour, depth), the resolve target and its colour.
  unsigned ms_fbo_ = 0, ms_colour_ = 0, ms_depth_ = 0, resolve_fbo_ = 0, resolve_colour_ = 0;
  int fbo_samples_ = 0, fbo_width_ = 0, fbo_height_ = 0;
  bool read_resolved_ = false;  // the last draw was multisampled: read_image reads the resolve target
};

// One picture, with a context made and destroyed for it.
Result<ImageRgba8> render_with_llvmpipe(const VertexArrays& vertices, const DrawState& state, int width, int height,
                                        const RgbaF& clear);

}  // namespace urushi::llvmpipe
