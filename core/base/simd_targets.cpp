#include "core/base/simd_targets.h"

#include <strings.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/base/simd_targets.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace urushi::simd {
namespace HWY_NAMESPACE {

std::int64_t ThisTarget() {
  return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace urushi::simd
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace urushi::simd {

HWY_EXPORT(ThisTarget);

namespace {

// The targets better than URUSHI_SIMD's, which no dispatch takes; read before main.
const std::int64_t capped = [] {
  const char* name = std::getenv("URUSHI_SIMD");
  if (!name) return std::int64_t{0};
  for (std::int64_t targets = HWY_TARGETS; targets != 0; targets &= targets - 1) {
    const std::int64_t target = targets & -targets;
    if (strcasecmp(name, hwy::TargetName(target)) != 0) continue;
    const std::int64_t better = HWY_TARGETS & (target - 1);  // lower bits are better targets
    hwy::DisableTargets(better);
    return better;
  }
  // A misspelt cap would silently measure the best target instead: say so, once, and run uncapped.
  std::string names;
  for (std::int64_t targets = HWY_TARGETS; targets != 0; targets &= targets - 1)
    names.append(names.empty() ? "" : ", ").append(hwy::TargetName(targets & -targets));
  std::fprintf(stderr, "urushi: URUSHI_SIMD=%.40s is not a target of this build (%s); ignored\n", name, names.c_str());
  return std::int64_t{0};
}();

}  // namespace

std::vector<std::int64_t> available_targets() {
  std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();  // best first
  return {targets.rbegin(), targets.rend()};
}

std::int64_t baseline_target() {
  return HWY_STATIC_TARGET;
}

const char* target_name(std::int64_t target) {
  return hwy::TargetName(target);
}

std::int64_t dispatched_target() {
  return HWY_DYNAMIC_DISPATCH(ThisTarget)();
}

// Both reset Highway's chosen target, so the next dispatch of any kernel chooses again.
void force_target(std::int64_t target) {
  hwy::SetSupportedTargetsForTest(target);
}

void allow_wide_vectors(bool allowed) {
  hwy::DisableTargets(allowed ? capped : HWY_TARGETS & ~HWY_STATIC_TARGET);
}

}  // namespace urushi::simd
#endif
