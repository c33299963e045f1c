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
                       PROPERTIES TIMEOUT ${URUSHI_TEST_TIMEOUT} ENVIRONMENT "${ARG_ENVIRONMENT}")
endfunction()

# A test's TIMEOUT guards against hangs. qemu-user runs float-heavy code up to 80 times slower than the host
# (Bvh.ClosestHitEqualsALinearScan: 1.4 s of CPU natively, 104 s under qemu), so cross-built tests get 5 times
# the native 300 s.
if(CMAKE_CROSSCOMPILING_EMULATOR)
  set(URUSHI_TEST_TIMEOUT 1500)
else()
  set(URUSHI_TEST_TIMEOUT 300)
endif()

file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/test-output)
# The shell prefix that runs one of the project's programs (URUSHI_BINARY, URUSHI_KIOSK_BINARY): empty natively;
# the emulator when cross-built (tools/arm64.sh), since the tests start them through `sh` and CI has no binfmt
# handler to run an ARM64 binary by its path.
string(JOIN " " URUSHI_RUN ${CMAKE_CROSSCOMPILING_EMULATOR})
if(URUSHI_RUN)
  string(APPEND URUSHI_RUN " ")
endif()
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
add_subdirectory(room)
add_subdirectory(nashiji)
add_subdirectory(fuzz)

# The link graph: only the `urushi` program links the command-line tool's library; the rasterizer's tests, the
# benchmarks, the tools and the kiosk link what they use. Ninja's link statements list the transitive closure, so
# the check reads them; link.test_raster_without_cli names the case that started it.
if(CMAKE_GENERATOR STREQUAL "Ninja")
  add_test(NAME link.test_raster_without_cli
           COMMAND ${CMAKE_COMMAND} -DNINJA_FILE=${PROJECT_BINARY_DIR}/build.ninja -DEXECUTABLE=test_raster
                   -DFORBIDDEN=$<TARGET_FILE_NAME:urushi_cli> -P ${CMAKE_CURRENT_SOURCE_DIR}/link_check.cmake)
  add_test(NAME link.only_urushi_links_the_cli
           COMMAND ${CMAKE_COMMAND} -DNINJA_FILE=${PROJECT_BINARY_DIR}/build.ninja -DEXECUTABLE=* -DALLOWED=urushi
                   -DFORBIDDEN=$<TARGET_FILE_NAME:urushi_cli> -P ${CMAKE_CURRENT_SOURCE_DIR}/link_check.cmake)
else()
  message(STATUS "link check: only with the Ninja generator (the presets use it)")
endif()

# No fused multiply-add anywhere in the project's machine code, the Highway kernels of every target included.
if(CMAKE_OBJDUMP)
  add_test(NAME fp.no_fused_multiply_add
           COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fused_multiply_add_check.cmake)
endif()

# The house's C++ format (.clang-format, clang-format 14): fails naming every file that differs.
add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/tools/format.sh --check)
set_tests_properties(format PROPERTIES SKIP_RETURN_CODE 77)
