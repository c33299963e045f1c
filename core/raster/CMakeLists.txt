urushi_module(raster
  SOURCES camera.cpp framebuffer.cpp rasterizer.cpp sampler.cpp setup.cpp texture.cpp vertex_stage.cpp
  DEPENDS urushi::base urushi::image urushi::geometry glm::glm)
