urushi_test(raster
  SOURCES sampler_test.cpp rasterizer_test.cpp golden_test.cpp aniso_test.cpp multisample_test.cpp shadow_test.cpp
          clip_plane_test.cpp stencil_test.cpp
  DEPENDS urushi::raster urushi::demo urushi::render urushi::llvmpipe_scenes)
