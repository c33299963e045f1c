// Internal to core/image (not part of its interface): what every format reader does before and after the
// library gets involved. Inputs are read whole into memory first by core/base's read_input_bytes, so a missing
// file, a directory or an empty file is reported in plain words before a decoder sees anything, and decoders
// then work on bytes whose length is known (truncation is detected at the exact byte, not by a stdio error).
// Files have no byte cap (a large photo is a photo); what a header claims is bounded by image_limits.h.
// Library messages are flattened to one line because every urushi error message is exactly one line.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/result.h"

namespace urushi {

// The whole file; errors for missing, unreadable, directory and zero-byte paths name the path.
Result<std::vector<std::byte>> read_input_file(const std::filesystem::path& path);

// At most `count` bytes from the start of the file, with the same errors as read_input_file.
Result<std::vector<std::byte>> read_input_head(const std::filesystem::path& path, std::size_t count);

// `message` with line breaks and runs of white space collapsed to single spaces, trimmed, never empty.
std::string one_line(std::string_view message);

}  // namespace urushi
