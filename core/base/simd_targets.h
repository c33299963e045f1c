// The instruction sets urushi's kernels are compiled for, and the one run-time choice among them. A kernel file
// (core/raster's coverage, fragment and sampler kernels) is compiled once per target by Highway's
// foreach_target.h — SSSE3, SSE4, AVX2 and AVX-512 on x86-64; NEON, SVE and SVE2 on ARM64, with SVE_256 and
// SVE2_128 for processors whose vectors are exactly that long — and Highway's dynamic dispatch picks the best
// target the processor supports, from one CPU-feature check (hwy::SupportedTargets). On x86-64 the baseline is
// Highway's SCALAR target (its EMU128 is marked broken before GCC 12.3): code written with Highway's ops takes
// one lane there, while code on simd.h's 4-lane types is plain SSE2 as in the rest of the binary. On ARM64 the
// baseline is NEON, which every ARM64 processor has, and no SCALAR target is compiled. Every target gives the
// same bits: the kernels are the same integer and float operations in the same order, and no multiply-add is
// fused (-ffp-contract=off, and no kernel calls MulAdd), which Determinism.WideVectorsGiveTheSamePicture checks
// target by target.
//
// The environment variable URUSHI_SIMD, set to a target's name (e.g. AVX2 or SVE, any case), caps dispatch at
// that target for the whole run: to measure what a wider one gains, or to keep a processor that throttles off
// AVX-512. Highway orders targets by its bits, so a cap at SVE also excludes SVE2 and the fixed-length SVE_256
// and SVE2_128. A name that is not a compiled target (SCALAR on ARM64, NEON on x86-64) is ignored, with one
// line on stderr naming the targets.
#pragma once

#include <cstdint>
#include <vector>

namespace urushi::simd {

// The targets compiled in and supported by this processor, best last, as Highway's target bits — within what
// force_target and allow_wide_vectors allow at the moment of the call.
std::vector<std::int64_t> available_targets();

// The bit of the baseline target, which every processor the binary runs on supports.
std::int64_t baseline_target();

// Highway's name of a target ("AVX2", "EMU128", …).
const char* target_name(std::int64_t target);

// The target the kernels dispatch to now.
std::int64_t dispatched_target();

// Restricts dispatch to one target (0: the best supported again); for tests and benchmarks. Not thread-safe:
// call it only between draws, with no draw in flight, as allow_wide_vectors.
void force_target(std::int64_t target);

// Whether kernels may take targets beyond the baseline (on by default; the URUSHI_SIMD cap stays). Off masks
// every other target until it is on again, whatever force_target asks. Between draws only, as force_target.
void allow_wide_vectors(bool allowed);

}  // namespace urushi::simd
