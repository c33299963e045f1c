# Nashiji (paper §2.2, §2.4, §5): flakes as superellipsoids in the coat, and the tests against them.
urushi_module(nashiji
  SOURCES
    superellipsoid.cpp
    coat.cpp distribution.cpp  # the coat and its flakes
    flake_field.cpp  # the flakes indexed for rays
    coat_slab.cpp  # the light's path through a coat, with optics.h and coat_lanes.h
    nashiji_tracer.cpp builtin_nashiji.cpp  # the renderer, the built-in lid
    stereo.cpp  # the two eyes' views, side-by-side and anaglyph pictures
    surface_chart.cpp  # the coat over a curved piece's UV chart, a locally flat shell
    exhibit_nashiji.cpp  # the nashiji pieces of an exhibit file
    coat_file.cpp  # nashiji coat files (urushi-nashiji 1), docs/nashiji_file.md
  DEPENDS
    urushi::base
    urushi::image
    urushi::raytrace
    urushi::exhibit
    urushi::brdf
    glm::glm)
target_link_libraries(urushi_nashiji PRIVATE urushi::json nlohmann_json::nlohmann_json)  # coat_file.cpp
