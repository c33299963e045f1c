# The core: pure computation, files as the only I/O. Each folder is one idea and one static library that links
# only the folders below it (see ARCHITECTURE.md); urushi::core bundles them for programs.
function(urushi_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(urushi_${name} STATIC ${ARG_SOURCES})
  add_library(urushi::${name} ALIAS urushi_${name})
  target_include_directories(urushi_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(urushi_${name} PUBLIC ${ARG_DEPENDS} PRIVATE urushi::options ${ARG_PRIVATE_DEPENDS})
endfunction()

add_subdirectory(base)
add_subdirectory(image)
add_subdirectory(geometry)
add_subdirectory(raster)
add_subdirectory(demo)
add_subdirectory(brdf)
add_subdirectory(spheremap)
add_subdirectory(hdr)
add_subdirectory(makie)

add_library(urushi_core INTERFACE)
add_library(urushi::core ALIAS urushi_core)
target_link_libraries(urushi_core INTERFACE urushi::base urushi::image urushi::geometry urushi::raster urushi::demo urushi::brdf urushi::spheremap urushi::hdr urushi::makie)
