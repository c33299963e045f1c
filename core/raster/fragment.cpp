#include "core/raster/fragment.h"

#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/raster/fragment.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace urushi::raster {
namespace HWY_NAMESPACE {
namespace {

// Writes a quad's shaded colours to the pixels of `mask` of one plane.
HWY_INLINE void write_quad(const FragmentProgram& program, const simd::u32x4& packed8, const QuadColour& colour, int qx,
                           int qy, unsigned mask, Framebuffer& fb) {
  if (program.eight_bit || fb.format() == Framebuffer::Format::kRgba8) {
    const simd::u32x4 packed = program.eight_bit ? packed8 : pack8(colour);
    for (int j = 0; j < 4; ++j)
      if (mask & (1u << j)) fb.colour8_row(qy + (j >> 1))[qx + (j & 1)] = packed[j];
  } else {
    f32x4 px[4] = {colour.r, colour.g, colour.b, colour.a};
    simd::transpose4(px[0], px[1], px[2], px[3]);  // channel vectors → one RGBA vector per pixel
    for (int j = 0; j < 4; ++j)
      if (mask & (1u << j))
        std::memcpy(&fb.colourf_row(qy + (j >> 1))[qx + (j & 1)].r, &px[j], sizeof px[j]);  // 4 floats
  }
}

// Phase 2 of a tile drawn with blending off: every quad of the dirty rectangle is shaded once per triangle
// visible in it (its ids from phase 1), and written. Returns the pixels shaded. Compiled once per target
// (core/base/simd_targets.h): shade_quad's 4-lane plane arithmetic gains most from VEX's broadcasts and
// three-operand forms, and it is lane for lane the same operations on every target, so the same bits.
std::size_t shade_visible(const FragmentProgram& program, const Chunk* chunks, const std::uint32_t* ids, int tx0,
                          int ty0, int dirty_x0, int dirty_y0, int dirty_x1, int dirty_y1, Framebuffer& fb) {
  std::size_t shaded_here = 0;
  // Slots outside the tile's part of the picture keep kNoTriangle, so quads need no bounds checks.
  static constexpr std::uint8_t kLanes[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  for (int qy = dirty_y0 & ~1; qy <= dirty_y1; qy += 2) {
    const std::uint32_t* row0 = ids + static_cast<std::size_t>(qy - ty0) * kTileSize;
    const std::uint32_t* row1 = row0 + kTileSize;
    for (int qx = dirty_x0 & ~1; qx <= dirty_x1; qx += 2) {
      const int i = qx - tx0;
      const std::uint32_t id[4] = {row0[i], row0[i + 1], row1[i], row1[i + 1]};
      // Setup wrote the attributes long before: ask for those of the triangles two quads on.
      if (i + 5 < kTileSize) {
        for (const std::uint32_t ahead : {row0[i + 4], row1[i + 5]})
          if (ahead != kNoTriangle) prefetch(chunks[ahead >> 16].triangles.attributes(ahead & 0xFFFFu).data, 2);
      }
      // Most quads inside a surface belong to one triangle: then there is one group of four.
      const bool whole = id[0] == id[1] && id[0] == id[2] && id[0] == id[3];
      if (whole && id[0] == kNoTriangle) continue;
      unsigned done = 0;
      for (int k = 0; k < 4; ++k) {
        if (id[k] == kNoTriangle || (done & (1u << k))) continue;
        unsigned mask = 0xFu;
        if (!whole) {
          mask = 1u << k;
          for (int j = k + 1; j < 4; ++j)
            if (id[j] == id[k]) mask |= 1u << j;
        }
        done |= mask;
        const TriangleAttributes attr = chunks[id[k] >> 16].triangles.attributes(id[k] & 0xFFFFu);
        if (program.eight_bit) {
          const simd::u32x4 packed = shade_quad8(program, attr, qx, qy, mask);
          if (mask == 0xFu) {
            std::memcpy(fb.colour8_row(qy) + qx, &packed, 8);
            std::memcpy(fb.colour8_row(qy + 1) + qx, reinterpret_cast<const char*>(&packed) + 8, 8);
          } else {
            for (int j = 0; j < 4; ++j)
              if (mask & (1u << j)) fb.colour8_row(qy + (j >> 1))[qx + (j & 1)] = packed[j];
          }
        } else {
          QuadColour colour;
          shade_quad(program, attr, qx, qy, mask, colour);
          write_quad(program, simd::u32x4{}, colour, qx, qy, mask, fb);
        }
        shaded_here += kLanes[mask];
      }
    }
  }
  return shaded_here;
}

// shade_visible for every sample of a multisampled target at once (docs/fixed_function.md §17): per quad, each
// triangle that won any of its pixels' samples is shaded once, for the pixels where it won one, and its colour
// (at the centres) written to exactly the samples it won. The same quad shading as shade_visible, so the same
// colours; a triangle seen by several samples is not shaded again for each.
std::size_t shade_visible_samples(const FragmentProgram& program, const Chunk* chunks, const std::uint32_t* const* ids,
                                  int tx0, int ty0, int dirty_x0, int dirty_y0, int dirty_x1, int dirty_y1,
                                  Framebuffer& fb) {
  std::size_t shaded_here = 0;
  static constexpr std::uint8_t kLanes[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  const int samples = fb.samples();
  for (int qy = dirty_y0 & ~1; qy <= dirty_y1; qy += 2) {
    const std::size_t row0 = static_cast<std::size_t>(qy - ty0) * kTileSize;
    for (int qx = dirty_x0 & ~1; qx <= dirty_x1; qx += 2) {
      const std::size_t i = row0 + static_cast<std::size_t>(qx - tx0);
      std::uint32_t id[Framebuffer::kMaxSamples][4] = {};
      bool whole = true;
      for (int s = 0; s < samples; ++s) {
        const std::uint32_t* slot = ids[s] + i;
        id[s][0] = slot[0];
        id[s][1] = slot[1];
        id[s][2] = slot[kTileSize];
        id[s][3] = slot[kTileSize + 1];
        for (int k = 0; k < 4; ++k) whole &= id[s][k] == id[0][0];
      }
      if (whole && id[0][0] == kNoTriangle) continue;
      unsigned done[Framebuffer::kMaxSamples] = {};  // per sample, the pixels written
      for (int s0 = 0; s0 < samples; ++s0) {
        for (int k0 = 0; k0 < 4; ++k0) {
          const std::uint32_t t = id[s0][k0];
          if (t == kNoTriangle || (done[s0] & (1u << k0))) continue;
          unsigned won[Framebuffer::kMaxSamples] = {}, mask = 0;
          for (int s = 0; s < samples; ++s) {
            for (int k = 0; k < 4; ++k)
              if (id[s][k] == t) won[s] |= 1u << k;
            done[s] |= won[s];
            mask |= won[s];
          }
          const TriangleAttributes attr = chunks[t >> 16].triangles.attributes(t & 0xFFFFu);
          simd::u32x4 packed8{};
          QuadColour colour{};
          if (program.eight_bit)
            packed8 = shade_quad8(program, attr, qx, qy, mask);
          else
            shade_quad(program, attr, qx, qy, mask, colour);
          for (int s = 0; s < samples; ++s)
            if (won[s]) write_quad(program, packed8, colour, qx, qy, won[s], fb.sample_plane(s));
          shaded_here += kLanes[mask];
        }
      }
    }
  }
  return shaded_here;
}

}  // namespace

ShadeVisibleFn SelectShadeVisible() {
  return &shade_visible;
}

ShadeVisibleSamplesFn SelectShadeVisibleSamples() {
  return &shade_visible_samples;
}

}  // namespace HWY_NAMESPACE
}  // namespace urushi::raster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace urushi::raster {

HWY_EXPORT(SelectShadeVisible);
HWY_EXPORT(SelectShadeVisibleSamples);

FragmentProgram::FragmentProgram(const DrawState& state, Framebuffer::Format target)
    : layout(state),
      cover(select_cover(state)),
      cover_samples(select_cover_samples(state)),
      clamp_fragments(target == Framebuffer::Format::kRgba8) {
  bool taken = false;  // the previous unit is sampled with the one before it
  for (int k = 0; k < layout.unit_count; ++k) {
    const TextureUnit& unit = state.units[static_cast<std::size_t>(layout.units[k])];
    const bool depth = unit.texture->format() == Texture::Format::kDepth;
    const bool aniso = !depth && unit.max_anisotropy > 1;  // llvmpipe's elliptical filter, in float only
    units[k] = {
        unit.texture,
        depth   ? nullptr
        : aniso ? sampling::select_aniso_sampler(*unit.texture, unit.filter, unit.wrap_s, unit.wrap_t)
                : sampling::select_sampler(*unit.texture, unit.filter, unit.wrap_s, unit.wrap_t),
        depth || aniso ? nullptr : sampling::select_sampler8(*unit.texture, unit.filter, unit.wrap_s, unit.wrap_t),
        nullptr,
        unit.env,
        layout.coordinate_plane[k]};
    units[k].projective = layout.units[k] == layout.projective_unit;
    if (depth)
      units[k].sample_shadow = sampling::select_shadow_sampler(unit.filter, unit.wrap_s, unit.wrap_t, unit.compare);
    // Two units reading the same coordinates with the same addressing find the same texels and weights:
    // sample them together (the kiosk's metal and coat sphere maps).
    const bool pairs = k > 0 && !taken && units[k - 1].plane == units[k].plane && !depth && units[k - 1].sample;
    taken = false;
    if (pairs) {
      const TextureUnit& previous = state.units[static_cast<std::size_t>(layout.units[k - 1])];
      if (previous.filter == unit.filter && previous.wrap_s == unit.wrap_s && previous.wrap_t == unit.wrap_t &&
          previous.max_anisotropy == 1 && unit.max_anisotropy == 1)
        units[k - 1].sample_pair =
            sampling::select_pair_sampler(*previous.texture, *unit.texture, unit.filter, unit.wrap_s, unit.wrap_t);
      taken = units[k - 1].sample_pair != nullptr;
    }
  }
  shade_visible = HWY_DYNAMIC_DISPATCH(SelectShadeVisible)();
  shade_visible_samples = HWY_DYNAMIC_DISPATCH(SelectShadeVisibleSamples)();
  // The makie pass without lighting — REPLACE of the residual texture, then INTERPOLATE with the sphere map —
  // needs no float colour at all: in 8 bits it is exactly (T·a + P·(255−a) + 127) div 255 (docs/fixed_function.md §14).
  eight_bit = target == Framebuffer::Format::kRgba8 && !layout.colour && layout.projective_unit < 0 &&
              layout.unit_count >= 1 && layout.unit_count <= 2 && units[0].env == TexEnv::kReplace &&
              units[0].sample8 &&
              (layout.unit_count == 1 || (units[1].env == TexEnv::kCombineInterpolate && units[1].sample8));
}

}  // namespace urushi::raster
#endif
