#include "core/brdf/brdf_source.h"

#include <cstddef>
#include <filesystem>
#include <vector>

#include "core/base/read_file.h"
#include "core/brdf/merl.h"
#include "core/brdf/presets.h"
#include "core/brdf/specular_frame_table.h"
#include "core/brdf/table_file.h"

namespace urushi {

Result<BrdfPtr> load_brdf(const std::string& spec) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(spec, ec);
  if (!std::filesystem::is_regular_file(status)) {
    // Not a file: a preset name, unless it looks like a path the user meant.
    if (spec.find('/') == std::string::npos && spec.find('.') == std::string::npos) return make_preset(spec);
    if (std::filesystem::exists(status)) return error_at(spec, "not a regular file");  // a FIFO would block
    return error_at(spec, "no such file (and not a preset name)");
  }
  Result<std::vector<std::byte>> head = read_input_prefix(spec, 64);
  if (!head) return head.error();
  const std::span<const std::byte> start(*head);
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
