#include "core/brdf/brdf_source.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "core/brdf/merl.h"
#include "core/brdf/presets.h"
#include "core/brdf/specular_frame_table.h"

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
  const auto got = static_cast<std::size_t>(in.gcount());
  if (looks_like_table(std::span<const std::byte>(head.data(), got))) {
    auto table = read_table(spec);
    if (!table) return table.error();
    return BrdfPtr(std::make_shared<SpecularFrameTable>(std::move(*table)));
  }
  // A MERL file starts with three int32 dimensions (90, 90, 180 in some order); anything else is no BRDF file
  // at all, which says more than the MERL reader's complaint about absurd dimensions would.
  bool merl_like = got >= 12;
  for (std::size_t k = 0; merl_like && k < 3; ++k) {
    std::uint32_t d = 0;
    for (int b = 3; b >= 0; --b) d = (d << 8) | std::to_integer<std::uint32_t>(head[4 * k + static_cast<std::size_t>(b)]);
    merl_like = d >= 1 && d <= 180;
  }
  if (!merl_like)
    return error_at(spec, "not a BRDF file: neither a specular-frame table (first line '" +
                              std::string(kTableMagic) + " 1') nor MERL binary (int32 dimensions 90, 90, 180)");
  auto merl = read_merl(spec);
  if (!merl) return merl.error();
  return BrdfPtr(*merl);
}

}  // namespace urushi
