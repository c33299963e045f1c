urushi_test(nashiji
  SOURCES
    superellipsoid_test.cpp
    distribution_test.cpp
    flake_field_test.cpp  # the field against a linear scan, the renderer against its formulas
    depth_test.cpp  # issue 8: stereo depth of flakes (tools/nashiji/depth_rig.h)
    zoom_test.cpp  # issue 8: a 4x zoom shows the same flakes in the same places
    coat_file_test.cpp  # issue 8: nashiji coat files (core/nashiji/coat_file.h)
  DEPENDS
    urushi::nashiji
    urushi::brdf)
