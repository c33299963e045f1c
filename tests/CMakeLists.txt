include(GoogleTest)

# One test executable per core module; each folder's CMakeLists calls urushi_test().
# ENVIRONMENT: variables set for every test of the binary.
function(urushi_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;ENVIRONMENT" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES})
  target_link_libraries(test_${name} PRIVATE ${ARG_DEPENDS} urushi::options GTest::gtest_main)
  target_compile_definitions(test_${name} PRIVATE
    URUSHI_FIXTURES="${PROJECT_SOURCE_DIR}/fixtures"
    URUSHI_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
  gtest_discover_tests(test_${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "${ARG_ENVIRONMENT}")
endfunction()

file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/test-output)
add_subdirectory(base)
add_subdirectory(json)
add_subdirectory(image)
add_subdirectory(geometry)
add_subdirectory(raster)
add_subdirectory(brdf)
add_subdirectory(spheremap)
add_subdirectory(hdr)
add_subdirectory(makie)
add_subdirectory(synth)
add_subdirectory(exhibit)
add_subdirectory(interaction)
add_subdirectory(platform)
add_subdirectory(render)
add_subdirectory(demo)
add_subdirectory(kiosk)
add_subdirectory(capture)
add_subdirectory(cli)
add_subdirectory(raytrace)
add_subdirectory(nashiji)
