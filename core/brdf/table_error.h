// How well a table (specular_frame_table.h, comparison_tables.h) — or any BRDF — reproduces a source BRDF, on
// a fixed, deterministic set of direction pairs. The paper claims for its specular-frame table "a high and
// almost uniform accuracy" with several hundred entries where a uniform normal-frame grid needs ~100 000
// (§3.1); these numbers are how urushi checks that claim (docs/brdf.md).
//
// The direction sets. Each holds kIncidences incidence angles ψ spread over [0°, 90°) — the validation set at
// ψ_j = (j + 1/4)·9°, the training set at (j + 3/4)·9°, so that no incidence of one is in the other — each
// with its own azimuth, and for each incidence a fixed number of outgoing directions ωo above the horizon:
//   40 % uniform over the hemisphere (in solid angle), and
//   15 % each uniform in cones of half-angle 1°, 3°, 10° and 30° about the specular direction s = mirror(ωi),
//   which is also where a lobe about the half vector sits for a fixed ωi; the 1° cone resolves the sharpest
//   lobe of the presets (red-metallic-paint, n = 3070, about 1° wide) and the 30° cone the broad ones.
// The specular direction itself is always the first ωo. Samples come from a fixed-seed generator
// (splitmix64), different seeds for the two sets, so every run, every machine, sees the same pairs.
//
// The error. Per pair and per linear RGB channel c, the relative error
//   e_c = |f̂_c − f_c| / max(f_c, kErrorFloor · peak_c(ψ)),
// with peak_c(ψ) the largest f_c the source takes over the set's directions at that incidence. The floor
// keeps the far tails of a sharp lobe — where f is a thousandth of the peak and invisible next to it in a
// sphere map — from dominating, while an error of the peak or its shoulders counts fully. A pair's error is
// the largest of its three channels (gold's blue channel is small but its colour shift shows); a set's RMS
// and maximum are over all its pairs.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/brdf/brdf.h"

namespace urushi {

inline constexpr int kIncidences = 10;
inline constexpr int kValidationPairsPerIncidence = 1000;
inline constexpr int kTrainingPairsPerIncidence = 320;
inline constexpr float kErrorFloor = 0.01f;  // of the peak at that incidence

struct DirectionPair {
  glm::vec3 wi;
  glm::vec3 wo;
};

struct DirectionSet {
  std::string name;               // "validation" or "training"
  std::vector<float> incidences;  // ψ of each group, radians
  int per_incidence = 0;          // pairs [j·per_incidence, (j + 1)·per_incidence) have incidence j
  std::vector<DirectionPair> pairs;
};

// The two fixed sets (built on each call; cheap).
DirectionSet validation_directions();
// `per_incidence` below the default gives a coarser training set for a first pass over many candidates.
DirectionSet training_directions(int per_incidence = kTrainingPairsPerIncidence);

// The source's values over a set, and the floors of the relative error, computed once so that many candidate
// tables can be measured against one source (table selection in tabulate()).
struct ErrorReference {
  const DirectionSet* set = nullptr;  // not owned; must outlive the reference
  std::vector<Rgb> values;            // f(ωi, ωo) per pair
  std::vector<Rgb> floors;            // kErrorFloor · peak per incidence, one per group
};

ErrorReference make_reference(const Brdf& source, const DirectionSet& set);

struct TableError {
  double rms = 0.0;
  double max = 0.0;
};

// The relative error of one value against the source value and floor (the definition above).
float relative_error(const Rgb& approx, const Rgb& source, const Rgb& floor);

TableError measure_error(const Brdf& approx, const ErrorReference& reference);
// The same from the approximation's values at the set's pairs, in order.
TableError measure_error(std::span<const Rgb> approx, const ErrorReference& reference);

// measure_error on the validation set.
TableError validation_error(const Brdf& approx, const Brdf& source);

}  // namespace urushi
