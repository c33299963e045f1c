// The specular-frame table's file (docs/brdf.md "Table file format"): text, one header line per key in a
// fixed order — the magic word and version, the source's name, the ψ, θ and φ axes, the interpolation and
// the values — then "entries N" and N lines "R G B" (ψ-major, then θ, then φ fastest), then "end". Every
// float is written in the shortest form that reads back to the same bits, so a table survives a write and a
// read bit for bit, lookups included.
//
// The reader goes through the file line by line (core/base/line_reader.h) and refuses, with one line
// "path:line: problem", anything it does not expect: another version, a key out of place, a count outside
// 1 … 4096 per axis or a grid past 2^24 entries (a corrupt header must not ask for gigabytes), an entry count
// that does not match the grid, an entry that is not a number, not finite or negative, and text after "end"
// other than blank lines.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>

#include "core/base/result.h"
#include "core/brdf/specular_frame_table.h"

namespace urushi {

// The first line: "urushi-specular-frame-table 1".
inline constexpr std::string_view kTableMagic = "urushi-specular-frame-table";
inline constexpr int kTableVersion = 1;

// Written atomically (core/base/atomic_file.h); entries round-trip bit-exactly.
Status write_table(const std::filesystem::path& path, const SpecularFrameTable& table);
// Errors are one line, "path:line: problem".
Result<SpecularFrameTable> read_table(const std::filesystem::path& path);
// Whether `bytes` begin like a table file (the magic word), for load_brdf() to tell tables from other files.
bool looks_like_table(std::span<const std::byte> bytes);

}  // namespace urushi
