#include "core/brdf/brdf_source.h"

#include <array>
#include <cstddef>
#include <filesystem>
#include <fstream>

#include "core/brdf/merl.h"
#include "core/brdf/presets.h"
#include "core/brdf/specular_frame_table.h"
#include "core/brdf/table_file.h"

namespace urushi {

Result<BrdfPtr> load_brdf(const std::string& spec) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec, ec)) {
    // Not a file: a preset name, unless it looks like a path the user meant.
    if (spec.find('/') != std::string::npos || spec.find('.') != std::string::npos)
      return error_at(spec, "no such file (and not a preset name)");
    return make_preset(spec);
  }
  std::array<std::byte, 64> head{};
  std::ifstream in(spec, std::ios::binary);
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const std::span<const std::byte> start(head.data(), static_cast<std::size_t>(in.gcount()));
  if (looks_like_table(start)) {
    auto table = read_table(spec);
    if (!table) return table.error();
    return BrdfPtr(std::make_shared<SpecularFrameTable>(std::move(*table)));
  }
  // Anything else is no BRDF file at all, which says more than the MERL reader's complaint about absurd
  // dimensions would.
  if (!looks_like_merl(start))
    return error_at(spec, "not a BRDF file: neither a specular-frame table (first line '" + std::string(kTableMagic) +
                              " 1') nor MERL binary (int32 dimensions 90, 90, 180)");
  auto merl = read_merl(spec);
  if (!merl) return merl.error();
  return BrdfPtr(*merl);
}

}  // namespace urushi
