#include "core/raster/sampler.h"

namespace urushi::sampling {
namespace {

template <Filter f, Wrap ws, Wrap wt>
SampleQuadFn by_format(Texture::Format format) {
  return format == Texture::Format::kRgba8 ? &sample_quad<f, ws, wt, Texture::Format::kRgba8>
                                           : &sample_quad<f, ws, wt, Texture::Format::kRgbaF>;
}

template <Filter f>
SampleQuadFn by_wrap(Texture::Format format, Wrap ws, Wrap wt) {
  if (ws == Wrap::kRepeat) {
    return wt == Wrap::kRepeat ? by_format<f, Wrap::kRepeat, Wrap::kRepeat>(format)
                               : by_format<f, Wrap::kRepeat, Wrap::kClampToEdge>(format);
  }
  return wt == Wrap::kRepeat ? by_format<f, Wrap::kClampToEdge, Wrap::kRepeat>(format)
                             : by_format<f, Wrap::kClampToEdge, Wrap::kClampToEdge>(format);
}

}  // namespace

SampleQuadFn select_sampler(const Texture& texture, Filter filter, Wrap wrap_s, Wrap wrap_t) {
  // Without a mip chain, trilinear filtering is bilinear (GL would call the texture incomplete; we are kinder).
  if (filter == Filter::kLinearMipmapLinear && texture.level_count() == 1) filter = Filter::kLinear;
  switch (filter) {
    case Filter::kNearest:
      return by_wrap<Filter::kNearest>(texture.format(), wrap_s, wrap_t);
    case Filter::kLinear:
      return by_wrap<Filter::kLinear>(texture.format(), wrap_s, wrap_t);
    case Filter::kLinearMipmapLinear:
      return by_wrap<Filter::kLinearMipmapLinear>(texture.format(), wrap_s, wrap_t);
  }
  return nullptr;
}

}  // namespace urushi::sampling
