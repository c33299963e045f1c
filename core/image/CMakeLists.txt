urushi_module(image
  SOURCES
    colour.cpp
    colour_difference.cpp
    compare.cpp
    exif.cpp
    exr.cpp
    file_input.cpp
    image.cpp
    image_io.cpp
    image_limits.cpp
    jpeg.cpp
    plot.cpp
    png.cpp
    text.cpp
  DEPENDS urushi::base glm::glm
  PRIVATE_DEPENDS PNG::PNG JPEG::JPEG OpenEXR::OpenEXR)
