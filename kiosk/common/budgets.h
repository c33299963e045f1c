// The budgets a user of the two programs can raise. What a picture's header may claim is core/image's pixel
// budget (image_limits.h), raised by --max-megapixels on the commands that read pictures (hdr, makie, render,
// trace). What a renderer's output needs is checked here before anything is allocated: width x height x
// supersample^2 pixels times the bytes each pixel costs in all the buffers the command holds at once, against
// --memory-budget-mb (default kDefaultOutputBudgetMb). Sizes inside a command's documented range can still need
// more memory than the machine has (fidelity at 8192x8192 and supersample 4 needs 23 GB); such a request is one
// line saying how much it needs, never a std::bad_alloc halfway through.
//
// The bytes per pixel are the slope of each command's peak resident memory between two output sizes, rounded
// up to leave room for what is allocated but not yet touched (docs/reliability.md has the measurements).
#pragma once

#include <cstdint>
#include <string>

#include "core/base/result.h"
#include "kiosk/common/args.h"

namespace urushi::cli {

// 4 GiB: the largest output of every renderer without supersampling (8192 x 8192) fits; the kiosk's, counted at
// 4 samples, up to 6400 x 3600.
inline constexpr int kDefaultOutputBudgetMb = 4096;
inline constexpr int kMaxOutputBudgetMb = 1 << 20;  // 1 TiB: beyond it the number is a typo

inline constexpr long long kRenderBytesPerPixel = 16;  // urushi render: 12.5 measured
inline constexpr long long kTraceBytesPerPixel = 24;   // urushi trace: 17.5
// urushi fidelity: 22.5 from 512² to 1024², but 41.9 at 8192² (tracer, comparison, heat map and report), and
// 17.5 per sample of the kiosk's frame.
inline constexpr long long kFidelityBytesPerPixel = 44;
inline constexpr long long kFidelitySupersampleBytes = 20;
inline constexpr long long kNashijiBytesPerPixel = 32;  // urushi nashiji, one eye: 25.1
// Two eyes and the stereo pictures: 60.8, and the in-memory PNG of the widest picture, written last.
inline constexpr long long kNashijiStereoBytesPerPixel = 72;
inline constexpr long long kSphereMapBytesPerPixel = 48;  // urushi spheremap: 38.1
// urushi-kiosk's frame at one sample, shadow masks, the mirror's image and room light included: 50.1 measured
// (quality medium). A multisampled frame adds each sample's colour, depth and stencil: 4 samples, 129.9 measured
// (quality high). The kiosk counts 4 samples whatever the exhibit asks, since a reload or the governor may
// choose them.
inline constexpr long long kKioskBytesPerPixel = 56;
inline constexpr long long kKioskBytesPerSample = 24;
inline constexpr int kKioskMaxSamples = 4;
// urushi makie, per photo pixel: the decomposition, the texture, its EXR copy and the three-panel preview.
inline constexpr long long kMakieBytesPerPixel = 64;

// --max-megapixels N (whole megapixels, 1 ... 1074) as a pixel budget; the default budget without it.
Result<std::int64_t> pixel_budget_option(const Args& args);

// --memory-budget-mb N (1 ... kMaxOutputBudgetMb), default kDefaultOutputBudgetMb.
Result<int> output_budget_option(const Args& args);

// Error "<command>: an output of WxH at supersample S needs N MB, over the budget of B MB (--memory-budget-mb
// raises it)" unless width * height * (bytes_per_pixel + supersample^2 * bytes_per_sample) fits in budget_mb.
Status check_output_memory(const std::string& command, long long width, long long height, long long bytes_per_pixel,
                           int budget_mb, int supersample = 1, long long bytes_per_sample = 0);

}  // namespace urushi::cli
