# One fuzz target per reader (tests/fuzz/fuzz_support.h says how they work). With URUSHI_BUILD_FUZZERS (the `fuzz`
# preset, clang) each is a libFuzzer program fuzz_<reader>, run by tools/fuzz.sh; in every other build the same
# source is linked with replay_main.cpp, and ctest's fuzz.<reader>.replay runs it over fixtures/fuzz/<reader>/,
# its seeds and regressions/ (every input that ever crashed it).
add_library(urushi_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(urushi_fuzz_support PUBLIC urushi::base PRIVATE urushi::options)
target_compile_definitions(urushi_fuzz_support PRIVATE URUSHI_FIXTURES="${PROJECT_SOURCE_DIR}/fixtures")
if(URUSHI_BUILD_FUZZERS)
  add_custom_target(fuzzers)
endif()

function(urushi_fuzz_target reader)
  if(URUSHI_BUILD_FUZZERS)
    set(target fuzz_${reader})
    add_executable(${target} ${reader}_fuzz.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers ${target})
  else()
    set(target fuzz_replay_${reader})
    add_executable(${target} ${reader}_fuzz.cpp replay_main.cpp)
    add_test(NAME fuzz.${reader}.replay COMMAND ${target} --timeout 10 ${PROJECT_SOURCE_DIR}/fixtures/fuzz/${reader})
    # Scratch files in the build tree: a replay that crashes skips the exit that would remove them.
    set_tests_properties(fuzz.${reader}.replay PROPERTIES TIMEOUT 300 LABELS fuzz
                         ENVIRONMENT URUSHI_FUZZ_SCRATCH=${PROJECT_BINARY_DIR}/test-output)
  endif()
  target_link_libraries(${target} PRIVATE ${ARGN} urushi_fuzz_support urushi::options)
  target_compile_definitions(${target} PRIVATE URUSHI_FIXTURES="${PROJECT_SOURCE_DIR}/fixtures")
endfunction()

urushi_fuzz_target(obj urushi::geometry)
urushi_fuzz_target(png urushi::image urushi::exhibit)
urushi_fuzz_target(jpeg urushi::image urushi::exhibit)
urushi_fuzz_target(exr urushi::image)
urushi_fuzz_target(merl urushi::brdf)
urushi_fuzz_target(brdf_table urushi::brdf)
urushi_fuzz_target(hdr_response urushi::hdr)
urushi_fuzz_target(bracket urushi::hdr)
urushi_fuzz_target(exhibit urushi::exhibit)
urushi_fuzz_target(nashiji_coat urushi::nashiji)
urushi_fuzz_target(recording urushi::interaction)

# The findings' messages (the replays above check only that nothing crashes, hangs or over-allocates).
if(NOT URUSHI_BUILD_FUZZERS)
  urushi_test(fuzz_findings SOURCES findings_test.cpp DEPENDS urushi::image urushi::json urushi::hdr)
endif()
