urushi_module(raster
  SOURCES bins.cpp blend.cpp camera.cpp coverage.cpp fragment.cpp framebuffer.cpp multisample.cpp rasterizer.cpp
          sampler.cpp sampler_aniso.cpp setup.cpp shadow_sampler.cpp stencil.cpp texture.cpp tiles.cpp vertex_stage.cpp
  DEPENDS urushi::base urushi::image urushi::geometry glm::glm
  PRIVATE_DEPENDS hwy::hwy)
