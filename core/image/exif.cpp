#include "core/image/exif.h"

#include <cmath>
#include <cstdint>

namespace urushi {
namespace {

constexpr std::uint16_t kExifIfdPointer = 0x8769;
constexpr std::uint16_t kExposureTime = 0x829A;
constexpr std::uint16_t kTypeLong = 4;
constexpr std::uint16_t kTypeIfd = 13;
constexpr std::uint16_t kTypeRational = 5;
constexpr std::uint16_t kTypeSignedRational = 10;

class TiffReader {
 public:
  TiffReader(std::span<const std::byte> bytes, bool little_endian) : bytes_(bytes), little_(little_endian) {}

  std::optional<std::uint32_t> read(std::uint64_t offset, int size) const {
    if (offset > bytes_.size() || bytes_.size() - offset < static_cast<std::uint64_t>(size)) {
      return std::nullopt;
    }
    std::uint32_t value = 0;
    for (int i = 0; i < size; ++i) {
      auto byte = std::to_integer<std::uint32_t>(bytes_[offset + (little_ ? size - 1 - i : i)]);
      value = value << 8 | byte;
    }
    return value;
  }
  std::optional<std::uint32_t> u16(std::uint64_t offset) const { return read(offset, 2); }
  std::optional<std::uint32_t> u32(std::uint64_t offset) const { return read(offset, 4); }

  struct Entry {
    std::uint32_t type = 0;
    std::uint32_t count = 0;
    std::uint64_t value_field = 0;  // offset of the 4-byte value/offset field
  };

  // The entry for `tag` in the IFD at `ifd`, if the IFD lies inside the buffer and has one.
  std::optional<Entry> find(std::uint32_t ifd, std::uint16_t tag) const {
    auto count = u16(ifd);
    // An IFD that does not fit is corrupt as a whole, even if the entry sought happens to come early.
    if (!count || bytes_.size() - (std::uint64_t{ifd} + 2) < 12 * std::uint64_t{*count}) return std::nullopt;
    for (std::uint32_t i = 0; i < *count; ++i) {
      std::uint64_t entry = std::uint64_t{ifd} + 2 + 12 * std::uint64_t{i};
      if (*u16(entry) == tag) return Entry{*u16(entry + 2), *u32(entry + 4), entry + 8};
    }
    return std::nullopt;
  }

  std::optional<double> rational(const Entry& entry) const {
    if ((entry.type != kTypeRational && entry.type != kTypeSignedRational) || entry.count < 1) {
      return std::nullopt;
    }
    auto offset = u32(entry.value_field);  // 8 bytes never fit in the 4-byte field, so this is an offset
    if (!offset) return std::nullopt;
    auto numerator = u32(*offset);
    auto denominator = u32(std::uint64_t{*offset} + 4);
    if (!numerator || !denominator) return std::nullopt;
    double n = *numerator, d = *denominator;
    if (entry.type == kTypeSignedRational) {
      n = static_cast<std::int32_t>(*numerator);
      d = static_cast<std::int32_t>(*denominator);
    }
    if (d == 0) return std::nullopt;
    double value = n / d;
    if (!(value > 0) || !std::isfinite(value)) return std::nullopt;
    return value;
  }

 private:
  std::span<const std::byte> bytes_;
  bool little_;
};

}  // namespace

std::optional<double> exif_exposure_time(std::span<const std::byte> tiff) {
  if (tiff.size() < 8) return std::nullopt;
  bool little;
  if (tiff[0] == std::byte{'I'} && tiff[1] == std::byte{'I'}) {
    little = true;
  } else if (tiff[0] == std::byte{'M'} && tiff[1] == std::byte{'M'}) {
    little = false;
  } else {
    return std::nullopt;
  }
  TiffReader reader(tiff, little);
  if (reader.u16(2) != 42u) return std::nullopt;
  auto ifd0 = reader.u32(4);
  if (!ifd0) return std::nullopt;

  if (auto pointer = reader.find(*ifd0, kExifIfdPointer);
      pointer && (pointer->type == kTypeLong || pointer->type == kTypeIfd) && pointer->count == 1) {
    if (auto exif_ifd = reader.u32(pointer->value_field)) {
      if (auto entry = reader.find(*exif_ifd, kExposureTime)) {
        if (auto value = reader.rational(*entry)) return value;
      }
    }
  }
  // Some writers put ExposureTime in IFD0 itself.
  if (auto entry = reader.find(*ifd0, kExposureTime)) return reader.rational(*entry);
  return std::nullopt;
}

}  // namespace urushi
