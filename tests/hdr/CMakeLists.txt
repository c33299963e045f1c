urushi_test(hdr
  SOURCES hdr_test.cpp bracket_test.cpp cli_test.cpp jpeg_bracket_test.cpp
  DEPENDS urushi::hdr urushi::synth urushi::image JPEG::JPEG ZLIB::ZLIB)
target_compile_definitions(test_hdr PRIVATE URUSHI_BINARY="${URUSHI_RUN}$<TARGET_FILE:urushi>")
add_dependencies(test_hdr urushi)
