urushi_test(nashiji
  SOURCES
    superellipsoid_test.cpp
    distribution_test.cpp
    flake_field_test.cpp  # the field against a linear scan, the renderer against its formulas
    depth_test.cpp  # issue 8: stereo depth of flakes (tools/nashiji/depth_rig.h)
    zoom_test.cpp  # issue 8: a 4x zoom shows the same flakes in the same places
    coat_file_test.cpp  # issue 8: nashiji coat files (core/nashiji/coat_file.h)
    curved_test.cpp  # issue 8: nashiji over curved pieces' UV charts, and in exhibit files
    lights_test.cpp  # the light limit, wherever lights are set
    optics_test.cpp  # the coat's optics are core/brdf's models
  DEPENDS
    urushi::nashiji
    urushi::brdf)
target_compile_definitions(test_nashiji PRIVATE URUSHI_EXHIBITS="${PROJECT_SOURCE_DIR}/exhibits")
