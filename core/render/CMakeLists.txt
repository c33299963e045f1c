urushi_module(render
  SOURCES exhibit_renderer.cpp tone_map.cpp makie_pass.cpp exhibit_scene.cpp quality_governor.cpp shadow_maps.cpp
          shadow_pass.cpp shadow_mask.cpp shadow_mask_kernel.cpp radiance_resolve.cpp room_light.cpp
          coat_transmittance.cpp planar_reflection.cpp
  DEPENDS urushi::base urushi::image urushi::geometry urushi::raster urushi::brdf urushi::spheremap urushi::demo
          urushi::exhibit urushi::interaction urushi::raytrace urushi::room glm::glm
  PRIVATE_DEPENDS hwy::hwy)
