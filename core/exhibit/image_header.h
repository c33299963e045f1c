// The size of a PNG or JPEG from its header alone, so that an exhibit's textures are checked against the
// memory budget when the file is read, without decoding gigabytes first. PNG keeps it in the IHDR chunk right
// after the signature; JPEG in its start-of-frame segment, reached by skipping the segments before it by their
// lengths (EXIF thumbnails can be tens of kilobytes), so only the headers are read, never the image data.
#pragma once

#include <filesystem>
#include <glm/glm.hpp>

#include "core/base/result.h"

namespace urushi {

// Width and height; an Error naming the file for anything that is not a readable PNG or JPEG header.
Result<glm::ivec2> read_image_size(const std::filesystem::path& path);

}  // namespace urushi
