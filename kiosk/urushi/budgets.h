// The two budgets a user of the command-line tool can raise. What a photo's header may claim is core/image's
// pixel budget (image_limits.h), raised by --max-megapixels on the commands that read photos (hdr, makie).
// What a renderer's output needs is checked here before anything is allocated: width x height x supersample^2
// pixels times the bytes each pixel costs in every buffer the command keeps at once, against
// --memory-budget-mb (default kDefaultOutputBudgetMb). Sizes inside a command's documented range can still
// need more memory than a kiosk PC has (fidelity at 8192x8192 and supersample 4 needs 25 GB); such a request
// is one line saying how much it needs, never a std::bad_alloc halfway through.
#pragma once

#include <cstdint>
#include <string>

#include "core/base/result.h"
#include "kiosk/common/args.h"

namespace urushi::cli {

// 4 GiB: the largest output of every renderer without supersampling (8192 x 8192) fits.
inline constexpr int kDefaultOutputBudgetMb = 4096;
inline constexpr int kMaxOutputBudgetMb = 1 << 20;  // 1 TiB: beyond it the number is a typo

// --max-megapixels N (whole megapixels, 1 ... 1074) as a pixel budget; the default budget without it.
Result<std::int64_t> pixel_budget_option(const Args& args);

// --memory-budget-mb N (1 ... kMaxOutputBudgetMb), default kDefaultOutputBudgetMb.
Result<int> output_budget_option(const Args& args);

// Error "<command>: a WxH output at supersample S needs N MB (...), over the budget of B MB (--memory-budget-mb)"
// unless width * height * supersample^2 * bytes_per_pixel fits in budget_mb. `what` names the buffers in the
// message ("float frame, depth and 8-bit picture").
Status check_output_memory(const std::string& command, long long width, long long height, int supersample,
                           long long bytes_per_pixel, const std::string& what, int budget_mb);

}  // namespace urushi::cli
