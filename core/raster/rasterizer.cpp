#include "core/raster/rasterizer.h"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <vector>

#include "core/base/simd_targets.h"
#include "core/raster/bins.h"
#include "core/raster/fragment.h"
#include "core/raster/multisample.h"
#include "core/raster/setup.h"
#include "core/raster/stencil.h"
#include "core/raster/tiles.h"

namespace urushi {
namespace {

using raster::kChunkTriangles;
constexpr std::size_t kVertexBatch = 4096;

}  // namespace

struct Rasterizer::Impl {
  explicit Impl(ThreadPool& p) : pool(p) {}
  ThreadPool& pool;
  std::vector<ClipVertex> vertices;
  std::vector<std::size_t> vertex_base, chunk_base;  // per batch of a draw, and one past the last
  std::vector<raster::Chunk> chunks;                 // kept between draws to reuse their memory
  std::size_t active_chunks = 0;
  std::vector<std::vector<std::uint32_t>> tile_ids;    // per worker
  std::vector<std::vector<std::uint32_t>> sample_ids;  // per worker, for multisampled targets
  std::vector<std::size_t> shaded;                     // per worker
  Statistics statistics;
};

void allow_wide_vectors(bool allowed) {
  simd::allow_wide_vectors(allowed);
}

Rasterizer::Rasterizer(ThreadPool& pool) : impl_(std::make_unique<Impl>(pool)) {}
Rasterizer::~Rasterizer() = default;
const Rasterizer::Statistics& Rasterizer::last_draw() const {
  return impl_->statistics;
}

void Rasterizer::clear(Framebuffer& target, const RgbaF& colour, float depth, std::uint8_t stencil) {
  constexpr int kBand = 32;  // rows per work item
  const int bands = (target.height() + kBand - 1) / kBand;
  const bool has_stencil = target.has_stencil();
  if (!has_stencil) target.clear_stencil(stencil);  // no plane: only the value is kept
  impl_->pool.parallel_for(static_cast<std::size_t>(bands), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand, y1 = std::min(target.height(), y0 + kBand);
    target.clear_rows(y0, y1, colour, depth);
    if (has_stencil) target.clear_stencil_rows(y0, y1, stencil);
  });
}

void Rasterizer::resolve(const Framebuffer& source, Framebuffer& out) {
  if (!out.is_resolve_target_of(source)) out = Framebuffer(source.width(), source.height(), source.format());
  constexpr int kBand = 32;  // rows per work item
  const int bands = (source.height() + kBand - 1) / kBand;
  impl_->pool.parallel_for(static_cast<std::size_t>(bands), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand;
    source.resolve_rows(y0, std::min(source.height(), y0 + kBand), out);
  });
}

void Rasterizer::draw(const Mesh& mesh, const DrawState& state, Framebuffer& target, const ClearValues* clear_first) {
  VertexArrays arrays;
  arrays.positions = mesh.positions;
  arrays.normals = mesh.normals;
  arrays.uvs = mesh.uvs;
  arrays.triangles = mesh.triangles;
  draw(arrays, state, target, clear_first);
}

void Rasterizer::draw(const VertexArrays& in, const DrawState& state, Framebuffer& target,
                      const ClearValues* clear_first) {
  draw_batches({&in, 1}, false, {}, state, target, clear_first);
}

void Rasterizer::draw(std::span<const VertexArrays> batches, const DrawState& state, Framebuffer& target,
                      const ClearValues* clear_first, std::span<const std::uint32_t> placement) {
#ifndef NDEBUG
  if (!placement.empty()) {  // a permutation: every batch set up once, by one thread
    assert(placement.size() == batches.size());
    std::vector<bool> seen(batches.size(), false);
    for (const std::uint32_t b : placement) {
      assert(b < batches.size() && !seen[b]);
      seen[b] = true;
    }
  }
#endif
  draw_batches(batches, true, placement, state, target, clear_first);
}

void Rasterizer::draw_batches(std::span<const VertexArrays> batches, bool batch_per_item,
                              std::span<const std::uint32_t> placement, const DrawState& state, Framebuffer& target,
                              const ClearValues* clear_first) {
  Impl& m = *impl_;
  m.statistics = {};
  for (const VertexArrays& in : batches) m.statistics.triangles_in += in.triangles.size();
  if (target.width() <= 0 || target.height() <= 0 || target.width() > kMaxViewport || target.height() > kMaxViewport)
    return;
  if (m.statistics.triangles_in == 0) {
    if (clear_first) clear(target, clear_first->colour, clear_first->depth, clear_first->stencil);
    return;
  }

  // Each batch's vertices from vertex_base[b] on, its triangles in chunks from chunk_base[b] on.
  const std::size_t batch_count = batches.size();
  m.vertex_base.assign(batch_count + 1, 0);
  m.chunk_base.assign(batch_count + 1, 0);
  for (std::size_t b = 0; b < batch_count; ++b) {
    const VertexArrays& in = batches[b];
    assert(in.normals.empty() || in.normals.size() == in.positions.size());
    assert(in.uvs.empty() || in.uvs.size() == in.positions.size());
    assert(in.colours.empty() || in.colours.size() == in.positions.size());
    m.vertex_base[b + 1] = m.vertex_base[b] + in.positions.size();
    m.chunk_base[b + 1] = m.chunk_base[b] + (in.triangles.size() + kChunkTriangles - 1) / kChunkTriangles;
  }
  const VertexProgram vertex_program(state);
  const AttributeLayout layout(state);
  m.vertices.resize(m.vertex_base[batch_count]);
  const int tiles_x = (target.width() + kTileSize - 1) / kTileSize;
  const int tiles_y = (target.height() + kTileSize - 1) / kTileSize;
  const std::size_t tile_count = static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y);
  const std::size_t chunk_count = m.chunk_base[batch_count];
  assert(chunk_count <= 0x10000);  // a chunk index must fit the upper half of a triangle id
  if (m.chunks.size() < chunk_count) m.chunks.resize(chunk_count);
  m.active_chunks = chunk_count;
  const bool culls_ccw = (state.cull == CullFace::kFront) == state.front_ccw;
  const SetupTarget setup_target{target.width(),
                                 target.height(),
                                 state.cull != CullFace::kNone && culls_ccw,
                                 state.cull != CullFace::kNone && !culls_ccw,
                                 target.samples(),
                                 state.clip_plane_enabled,
                                 state.clip_plane_enabled ? clip_space_plane(state) : glm::vec4(0.0f)};

  // 1. Vertices.
  auto run_vertices = [&](std::size_t b, std::size_t begin, std::size_t end) {
    ClipVertex* out = m.vertices.data() + m.vertex_base[b];
    run_vertex_stage(vertex_program, batches[b], begin, end, out);
    for (std::size_t i = begin; i < end; ++i) project_vertex(out[i], setup_target, layout);
  };
  // 2. Setup and binning, chunk by chunk.
  auto set_up = [&](std::size_t b, std::size_t c) {
    const VertexArrays& in = batches[b];
    const ClipVertex* vertices = m.vertices.data() + m.vertex_base[b];
    const std::size_t vertex_count = in.positions.size();
    raster::Chunk& chunk = m.chunks[c];
    chunk.triangles.reset(layout.stride());
    const std::size_t begin = (c - m.chunk_base[b]) * kChunkTriangles;
    const std::size_t end = std::min(in.triangles.size(), begin + kChunkTriangles);
    for (std::size_t t = begin; t < end; ++t) {
      const glm::uvec3& tri = in.triangles[t];
      if (tri.x >= vertex_count || tri.y >= vertex_count || tri.z >= vertex_count) continue;
      setup_triangle(vertices[tri.x], vertices[tri.y], vertices[tri.z], setup_target, layout, chunk.triangles);
    }
    raster::bin_triangles(chunk, tiles_x, tile_count);
  };
  if (batch_per_item) {
    // Both stages of a batch on one thread: a batch made on that thread is read from its cache, and so are
    // the vertices its setup reads.
    m.pool.parallel_for(batch_count, [&](std::size_t item, unsigned) {
      const std::size_t b = placement.empty() ? item : placement[item];
      run_vertices(b, 0, batches[b].positions.size());
      for (std::size_t c = m.chunk_base[b]; c < m.chunk_base[b + 1]; ++c) set_up(b, c);
    });
  } else {
    for (std::size_t b = 0; b < batch_count; ++b) {
      const std::size_t vertex_count = batches[b].positions.size();
      m.pool.parallel_for((vertex_count + kVertexBatch - 1) / kVertexBatch, [&](std::size_t item, unsigned) {
        const std::size_t begin = item * kVertexBatch;
        run_vertices(b, begin, std::min(vertex_count, begin + kVertexBatch));
      });
      m.pool.parallel_for(m.chunk_base[b + 1] - m.chunk_base[b],
                          [&](std::size_t item, unsigned) { set_up(b, m.chunk_base[b] + item); });
    }
  }
  for (std::size_t c = 0; c < chunk_count; ++c) m.statistics.triangles_set_up += m.chunks[c].triangles.size();

  // 3. Tiles. The tiles clear colour and depth as they go; the stencil, one byte a sample, is cleared here (a
  // target without a stencil plane only keeps the value), and its plane made before the threads start.
  if (clear_first) target.clear_stencil(clear_first->stencil);
  if (state.stencil.enabled) target.ensure_stencil();
  const raster::FragmentProgram program(state, target.format());
  m.tile_ids.resize(m.pool.size());
  m.shaded.assign(m.pool.size(), 0);
  if (state.stencil.enabled) {
    m.sample_ids.resize(m.pool.size());
    m.pool.parallel_for(tile_count, [&](std::size_t tile, unsigned worker) {
      m.shaded[worker] +=
          raster::raster_tile_stencil(static_cast<int>(tile), tiles_x, state, program, clear_first, m.chunks.data(),
                                      m.active_chunks, m.tile_ids[worker], m.sample_ids[worker], target);
    });
  } else if (target.samples() > 1) {
    m.sample_ids.resize(m.pool.size());
    m.pool.parallel_for(tile_count, [&](std::size_t tile, unsigned worker) {
      m.shaded[worker] += raster::raster_tile_multisampled(static_cast<int>(tile), tiles_x, state, program, clear_first,
                                                           m.chunks.data(), m.active_chunks, m.tile_ids[worker],
                                                           m.sample_ids[worker], target);
    });
  } else {
    m.pool.parallel_for(tile_count, [&](std::size_t tile, unsigned worker) {
      m.shaded[worker] += raster::raster_tile(static_cast<int>(tile), tiles_x, state, program, clear_first,
                                              m.chunks.data(), m.active_chunks, m.tile_ids[worker], target);
    });
  }
  for (std::size_t n : m.shaded) m.statistics.fragments_shaded += n;
}

}  // namespace urushi
