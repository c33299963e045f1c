// Wavefront OBJ in and out. The loader streams the file through a small buffer and scans it line by line
// with std::from_chars, because per-token iostreams are an order of magnitude too slow for million-triangle
// scans of lacquer ware (a million triangles load in a fraction of a second). OBJ indexes positions, uvs and
// normals separately while a Mesh shares one index, so every distinct (v, vt, vn) triple a face uses becomes
// one vertex. Those vertices are numbered in the order of the file's `v` statements (ties broken by vt, then
// vn), not in order of first use, so write_obj followed by load_obj gives back the same mesh index for index,
// and a scanned model keeps the vertex locality its exporter gave it. Vertices no face uses are dropped.
//
// Faces: `i`, `i/j`, `i//k`, `i/j/k`, negative (relative) indices, any number of corners (see polygon.h).
// A vertex without a `vn` gets the area-weighted normal of every face around its position — accumulated per
// position, not per vertex, so a uv seam does not become a shading crease. A vertex without `vt` gets uv
// (0, 0). `o g s usemtl mtllib l p vp` and a few other non-geometry statements are accepted and ignored;
// free-form geometry and unknown statements are errors, because skipping them would silently lose surface.
// Every error is one line "file:line: problem".
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "core/base/result.h"
#include "core/geometry/mesh.h"

namespace urushi {

// Larger files are refused before reading: 512 MB is about five million triangles, far beyond a kiosk model,
// and a multi-gigabyte file is more likely a wrong path than a mesh.
inline constexpr std::uintmax_t kMaxObjFileBytes = std::uintmax_t{512} << 20;

Result<Mesh> load_obj(const std::filesystem::path& path);

// The parser behind load_obj for text already in memory; `name` stands for the file in error messages.
Result<Mesh> parse_obj(std::string_view text, std::string_view name);

// Writes v/vt/vn per vertex (shortest round-trip decimal form) and `f a/a/a b/b/b c/c/c` per triangle, into
// memory first and then atomically onto `path`. An invalid mesh is refused with validate()'s message.
Status write_obj(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace urushi
