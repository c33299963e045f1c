# The tests write variant files with libpng and OpenEXR directly (palette PNGs, luminance EXRs, ...)
# to exercise readers on inputs urushi itself never writes.
urushi_test(image
  SOURCES
    bad_input_test.cpp
    budget_test.cpp
    colour_test.cpp
    colour_difference_test.cpp
    compare_test.cpp
    exr_test.cpp
    image_test.cpp
    image_io_test.cpp
    jpeg_test.cpp
    plot_test.cpp
    png_test.cpp
  DEPENDS urushi::image PNG::PNG ZLIB::ZLIB OpenEXR::OpenEXR)

# Regenerates fixtures/image/; see fixtures/image/README.md.
add_executable(make_image_fixtures EXCLUDE_FROM_ALL make_fixtures.cpp)
target_link_libraries(make_image_fixtures PRIVATE urushi::image JPEG::JPEG urushi::options)
