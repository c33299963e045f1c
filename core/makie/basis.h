// The colour basis of paper §4.2. The photo's radiance at a texel is T = p·m + Σ_l q_l·c_l (Eq. 1): p the
// fraction of metal, q_l the fraction of coloured urushi l, m and c_l their linear RGB colours under the
// shoot's light. Writing the colours as the columns of A = [c1 c2 c3], T′ = A⁻¹T and m′ = A⁻¹m (Eq. 3) turn
// Eq. 1 into T′ = p·m′ + q (Eq. 2); because urushi colours are not intermixed, at most one q_l is non-zero
// inside a patch, every q_l ≥ 0, so each ratio T′_l / m′_l = p + q_l / m′_l is an upper bound of p that is
// exact wherever q_l = 0, and p = min_l T′_l / m′_l (Eq. 4).
//
// Fewer than three urushi colours: the basis is completed with unit vectors, and the min of Eq. 4 runs over
// the completing components too. They stand for "urushi" that covers no texel (q = 0 everywhere), so their
// ratio is p exactly; leaving them out would be wrong with one colour, where the only real ratio is
// p + q_1/m′_1 and never p inside the patch. With two colours the completing vector is c1 × c2 (the part of
// colour space no urushi reaches; only metal moves T along it). With one colour it is the part of m
// orthogonal to c1, which makes p = (u·T)/(u·m), the projection that removes c1 exactly, and a third vector
// orthogonal to both carries no metal (m′_3 = 0) and is left out of the min.
//
// m outside the cone of the c_l (some m′_l ≤ 0, e.g. a greenish gold against red, green and white urushi):
// inside the patch of such an l the ratio T′_l/m′_l falls *below* p, so Eq. 4 uses only the components with
// m′_l > 0; the basis reports which were dropped.
//
// Ill-conditioned bases: the condition number is that of A with every column scaled to unit length, so it
// measures how alike the colours' *directions* are, not their brightness (a dark and a light urushi are
// fine). Two colours at an angle θ give cot(θ/2): 23 at 5°, 57 at 2°. Above the limit the basis is refused,
// naming the two most alike colours, because Eq. 3 would then amplify the photo's noise into p by that
// factor.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace urushi {

// Default refusal limit on the column-normalised condition number of A (≈ 2.3° between two colours).
inline constexpr float kMaxMakieCondition = 50.0f;

struct MakieColours {
  std::vector<glm::vec3> urushi;  // c_1 … c_n, 1 ≤ n ≤ 3, linear RGB, each ≥ 0 and not black
  glm::vec3 metal{0.0f};          // m
};

struct MakieBasis {
  int urushi_count = 0;         // n real colours; columns n … 2 of `columns` complete the basis
  glm::mat3 columns{1.0f};      // A: real colours then completing unit vectors
  glm::mat3 inverse{1.0f};      // A⁻¹ (Eq. 3)
  glm::vec3 metal{0.0f};        // m
  glm::vec3 metal_prime{0.0f};  // m′ = A⁻¹ m
  // 1 / m′_l for the components Eq. 4 takes its min over, 0 for the others (m′_l ≤ 0 or no metal there).
  glm::vec3 inverse_metal_prime{0.0f};
  std::array<bool, 3> used{};     // which components enter the min
  std::vector<int> outside_cone;  // real colours l (0-based) dropped because m′_l ≤ 0
  float condition = 1.0f;         // column-normalised condition number of A
};

// Builds A, A⁻¹ and m′. Errors (one line, `where` first): a colour negative, non-finite or black, more than
// three or no urushi colour, colours too alike (condition above `max_condition`, the two colours named),
// metal along a single urushi colour or with no positive component in the basis.
Result<MakieBasis> make_makie_basis(const MakieColours& colours, float max_condition = kMaxMakieCondition,
                                    const std::string& where = "makie colours");

// The 2-norm condition number of a 3×3 matrix (ratio of largest to smallest singular value); infinity when
// singular.
float condition_number(const glm::mat3& m);

}  // namespace urushi
