// Exhibit files: JSON documents ("format": "urushi-exhibit 1") read into an Exhibit (exhibit.h), and written
// back. docs/exhibit.md is the schema. Reading is strict, because a kiosk runs unattended for months and a
// typo that silently fell back to a default would never be noticed: every key must be known, of the right
// type and in range, every file it names must exist, and the textures must fit the memory budget (checked
// from the image headers, before anything is decoded). The first problem ends the reading with one line:
//   "<file>:<line>:<column>: syntax error ..."            for JSON that does not parse, and otherwise
//   "<file>: <key as a JSON path, e.g. pieces[1].texture>: <problem>"
// An unknown key names the nearest allowed one when it looks like a typo, and lists the allowed keys otherwise.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/base/result.h"
#include "core/exhibit/exhibit.h"

namespace urushi {

// Exhibit files larger than this are refused unread: an exhibit is a page of settings, not data.
inline constexpr std::uintmax_t kMaxExhibitFileBytes = std::uintmax_t{1} << 20;

// `text` is the content of `file`; relative paths inside resolve against file's folder, and errors name `file`.
Result<Exhibit> parse_exhibit(std::string_view text, const std::filesystem::path& file);

Result<Exhibit> read_exhibit(const std::filesystem::path& file);

// Every key written out, defaults included, paths relative to `folder` (where the file will be), colours as
// "#rrggbb" where that is exact. parse_exhibit of the result, in that folder, gives `exhibit` back.
std::string exhibit_to_json(const Exhibit& exhibit, const std::filesystem::path& folder);

// The bytes one RGBA8 texture of width × height takes with its mip chain (each level half the last, at
// least 1, as core/raster builds them): what kiosk.texture_budget_mb bounds, summed over the distinct textures.
std::uintmax_t texture_bytes(int width, int height);

}  // namespace urushi
