// The smallest EXIF reader that answers what urushi needs (the exposure time of HDR bracket shots): a
// bounds-checked walk of a TIFF structure in either byte order, visiting only IFD0 and the Exif sub-IFD,
// so a hostile file can neither read outside the buffer nor send the walk round in circles.
#pragma once

#include <cstddef>
#include <optional>
#include <span>

namespace urushi {

// `tiff` is the TIFF structure in an APP1 segment, after its "Exif\0\0" prefix. Returns ExposureTime
// (tag 0x829A) in seconds if present, well-formed and positive; looks in the Exif IFD, then in IFD0.
std::optional<double> exif_exposure_time(std::span<const std::byte> tiff);

}  // namespace urushi
