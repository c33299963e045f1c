// The fixed-function rasterizer: OpenGL 1.3's pipeline as llvmpipe computes it (docs/fixed_function.md), on the CPU.
//
// How a draw runs (this file's draw, in rasterizer.cpp, runs the three phases):
// 1. The vertex stage (vertex_stage.h) transforms, lights and texgens vertices in parallel ranges.
// 2. Triangle setup (setup.h: clipping, culling, fixed-point edges, attribute planes) runs in fixed chunks of
//    triangles; each chunk bins its triangles into kTileSize² screen tiles (bins.h), keeping submission order
//    within a bin.
// 3. Tiles (tiles.h) are rasterized on the thread pool, each by one thread, reading the bins of every chunk in
//    order. A tile's pixels depend only on its bins, so the picture is bit-identical whatever the thread count.
// Within a tile, when blending is off the fragment stage is deferred: a first pass resolves coverage and the
//    depth test into a per-pixel triangle index (coverage.h), and a second pass shades each visible pixel once
//    (fragment.h). The result is exactly that of shading every fragment in order — with blending off, a pixel
//    ends with the colour of the last fragment that passed its depth test — but hidden surfaces cost no
//    texturing. With blending on, fragments are shaded and blended in submission order (blend.h).
// Textures are sampled per 2×2 pixel quad (sampler.h), so the level of detail comes from the quad's
// differences. The coverage pass, the deferred fragment pass and the samplers are compiled once per instruction
// set and dispatched at run time (core/base/simd_targets.h), with the same bits on every one.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "core/base/thread_pool.h"
#include "core/geometry/mesh.h"
#include "core/raster/framebuffer.h"
#include "core/raster/state.h"
#include "core/raster/vertex_stage.h"

namespace urushi {

inline constexpr int kTileSize = 64;

// Whether draws may use the instruction sets beyond the baseline where the processor has them (SSSE3 to AVX-512
// on x86-64, SVE on ARM64; core/base/simd_targets.h): on by default; the pictures are the same bits either way,
// which the tests check target by target. Only between draws, with no draw in flight.
void allow_wide_vectors(bool allowed);

class Rasterizer {
 public:
  explicit Rasterizer(ThreadPool& pool);
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  struct ClearValues {
    RgbaF colour;
    float depth = 1.0f;
    std::uint8_t stencil = 0;  // glClearStencil (docs/fixed_function.md §21)
  };

  // Draws indexed triangles into `target` (whose size must be within kMaxViewport). Indices must be in range
  // (Mesh loaders check them); normals/uvs/colours, when given, have one entry per position. With
  // `clear_first`, the draw is glClear then the draw, but each tile is cleared just before it is drawn, while
  // it sits in the cache: for draws that blend into their target (sphere maps, §3.3), the clear then costs no
  // extra pass over memory.
  void draw(const VertexArrays& vertices, const DrawState& state, Framebuffer& target,
            const ClearValues* clear_first = nullptr);
  void draw(const Mesh& mesh, const DrawState& state, Framebuffer& target, const ClearValues* clear_first = nullptr);
  // Several small vertex arrays drawn with one state as one draw: the same pixels, blended in the same order,
  // as one draw of their concatenation. Each array's vertex stage and setup run on one thread, one array per
  // work item, so that arrays built on the pool (a sphere map's light meshes, §3.3) are set up by the thread
  // that built them while they sit in its cache. `placement`, if given, is a permutation of the arrays: the
  // order in which they are handed to the pool, whose threads take contiguous shares of it as they take
  // contiguous shares of the tiles (bottom rows first); arrays listed by where they lie on the screen, bottom
  // first, are then mostly set up by the thread that will rasterize them. It changes no pixel. Arrays of more
  // than a few thousand triangles gain nothing.
  void draw(std::span<const VertexArrays> batches, const DrawState& state, Framebuffer& target,
            const ClearValues* clear_first = nullptr, std::span<const std::uint32_t> placement = {});

  // glClear of colour, depth and stencil, on the thread pool (a 1080p frame is 16 MB to write). A target without
  // a stencil plane only remembers the stencil value (Framebuffer::clear_stencil).
  void clear(Framebuffer& target, const RgbaF& colour, float depth = 1.0f, std::uint8_t stencil = 0);
  // Framebuffer::resolve_into on the thread pool: a multisampled frame's box-filtered picture in `out`.
  void resolve(const Framebuffer& source, Framebuffer& out);

  struct Statistics {
    std::size_t triangles_in = 0;      // submitted
    std::size_t triangles_set_up = 0;  // after clipping and culling, inside the viewport
    std::size_t fragments_shaded = 0;
  };
  const Statistics& last_draw() const;

 private:
  void draw_batches(std::span<const VertexArrays> batches, bool batch_per_item,
                    std::span<const std::uint32_t> placement, const DrawState& state, Framebuffer& target,
                    const ClearValues* clear_first);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace urushi
