urushi_test(render
  SOURCES render_test.cpp exhibit_scene_test.cpp quality_governor_test.cpp shadow_test.cpp
          shadow_map_test.cpp shadow_mask_test.cpp reflection_test.cpp
  DEPENDS urushi::render urushi::geometry urushi::brdf urushi::exhibit)
