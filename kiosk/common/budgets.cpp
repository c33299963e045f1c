#include "kiosk/common/budgets.h"

#include "core/image/image.h"
#include "core/image/image_limits.h"

namespace urushi::cli {

Result<std::int64_t> pixel_budget_option(const Args& args) {
  if (!args.text("max-megapixels")) return kDefaultPixelBudget;
  constexpr int kMaxMegapixels = static_cast<int>(static_cast<long long>(kMaxImageSide) * kMaxImageSide / 1000000 + 1);
  auto mp = args.integer("max-megapixels", 0, 1, kMaxMegapixels);
  if (!mp) return mp.error();
  return static_cast<std::int64_t>(*mp) * 1000000;
}

Result<int> output_budget_option(const Args& args) {
  return args.integer("memory-budget-mb", kDefaultOutputBudgetMb, 1, kMaxOutputBudgetMb);
}

Status check_output_memory(const std::string& command, long long width, long long height, long long bytes_per_pixel,
                           int budget_mb, int supersample, long long bytes_per_sample) {
  const long double per_pixel =
      bytes_per_pixel + static_cast<long double>(supersample) * supersample * bytes_per_sample;
  const long double bytes = static_cast<long double>(width) * height * per_pixel;
  const long double mb = bytes / (1 << 20);
  if (mb <= budget_mb) return {};
  std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (supersample > 1) size += " at supersample " + std::to_string(supersample);
  return error_at(command, "an output of " + size + " needs " + std::to_string(static_cast<long long>(mb + 0.5L)) +
                               " MB, over the budget of " + std::to_string(budget_mb) +
                               " MB (--memory-budget-mb raises it)");
}

}  // namespace urushi::cli
