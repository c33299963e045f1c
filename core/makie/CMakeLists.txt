# The makie decomposition of paper §4.2: photo -> metal fraction p (alpha) and urushi residual (RGB).
# 8/16-bit photos are linearised by core/hdr's transfer curves.
urushi_module(makie
  SOURCES basis.cpp decompose.cpp photo.cpp texture.cpp
  DEPENDS urushi::base urushi::image urushi::hdr glm::glm)
