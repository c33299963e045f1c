// The two foils the specular-frame table (specular_frame_table.h) is measured against, built from any BRDF
// within the same budget of RGB entries, with the same interpolation (TableGrid, table_grid.h) and the same
// care at the horizon, so that what differs is only where the nodes sit:
//
// - NormalFrameGrid, f(θi, θo, Δφ): the "spherical coordinate system with polar axis along the surface normal
//   and a uniform grid of points" that the paper (§3.1) says needs "up to hundred thousand of tabular
//   entries" for a specular peak. θi, θo uniform on [0, π/2], Δφ = |φo − φi| uniform on [0, π] (folded by the
//   symmetry of an isotropic BRDF about the plane of incidence).
// - HalfDifferenceGrid, f(θh, θd, φd): Rusinkiewicz's (1998) halfway/difference coordinates, which the paper
//   cites (§3.1) and which MERL's measured BRDFs use: h = (ωi + ωo)/|ωi + ωo| with polar angle θh, and d = ωi
//   in the frame where h is the pole, (θd, φd), φd folded to [0, π] by the same mirror symmetry. θd and φd
//   uniform; θh uniform (grading 1) or, as MERL stores it, uniform in √θh (grading 2: θh_k =
//   (π/2)(k/(N−1))²). Ngan et al. 2005 found that lobes about h fit measured paints better than lobes about
//   s, so this grid is the serious competitor; docs/brdf.md says where each wins.
//
// Only the mirror symmetry is used, as for the specular-frame table; reciprocity would halve the normal-frame
// and half-difference grids (θi ↔ θo, φd ↔ φd + π) but not the specular-frame one.
#pragma once

#include "core/base/result.h"
#include "core/brdf/brdf.h"
#include "core/brdf/table_error.h"
#include "core/brdf/table_grid.h"

namespace urushi {

struct NormalFrameLayout {
  int n_theta_i = 8;
  int n_theta_o = 8;
  int n_phi = 8;
  bool centred = false;  // θi and θo nodes at cell centres (as MERL's bins), or on both ends
  TableOptions options;
  int entries() const { return n_theta_i * n_theta_o * n_phi; }
};

class NormalFrameGrid final : public Brdf {
 public:
  static NormalFrameGrid build(const Brdf& source, const NormalFrameLayout& layout);
  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override;
  std::string name() const override;
  const NormalFrameLayout& layout() const { return layout_; }
  const std::vector<Rgb>& entries() const { return grid_.entries(); }

 private:
  NormalFrameGrid(const NormalFrameLayout& layout, TableGrid grid, std::string source_name)
      : layout_(layout), grid_(std::move(grid)), source_name_(std::move(source_name)) {}
  NormalFrameLayout layout_;
  TableGrid grid_;
  std::string source_name_;
};

struct HalfDifferenceLayout {
  int n_theta_h = 8;
  int n_theta_d = 8;
  int n_phi_d = 8;
  float theta_h_grading = 1.0f;  // 1 uniform, 2 MERL's √θh
  bool theta_d_centred = false;  // θd nodes at cell centres, or on both ends
  TableOptions options;
  int entries() const { return n_theta_h * n_theta_d * n_phi_d; }
};

struct HalfDifferenceCoordinates {
  float theta_h;  // [0, π/2]
  float theta_d;  // [0, π/2]
  float phi_d;    // folded, [0, π]
};
HalfDifferenceCoordinates half_difference_coordinates(const glm::vec3& wi, const glm::vec3& wo);
// The pair with those coordinates, h in the xz-plane; either direction may be below the horizon.
DirectionPair half_difference_directions(float theta_h, float theta_d, float phi_d);

class HalfDifferenceGrid final : public Brdf {
 public:
  static HalfDifferenceGrid build(const Brdf& source, const HalfDifferenceLayout& layout);
  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override;
  std::string name() const override;
  const HalfDifferenceLayout& layout() const { return layout_; }
  const std::vector<Rgb>& entries() const { return grid_.entries(); }

 private:
  HalfDifferenceGrid(const HalfDifferenceLayout& layout, TableGrid grid, std::string source_name)
      : layout_(layout), grid_(std::move(grid)), source_name_(std::move(source_name)) {}
  HalfDifferenceLayout layout_;
  TableGrid grid_;
  std::string source_name_;
};

// The best grid of each kind within `budget` entries (16 ≤ budget ≤ 10^7), chosen as tabulate() chooses:
// every split of the budget among the axes (two counts from the candidate list, the third what the budget
// leaves), with the polar axes that reach the horizon centred or not, by the RMS relative error on the
// training directions.
Result<NormalFrameGrid> tabulate_normal_frame(const Brdf& source, int budget, TableOptions options = {});
Result<HalfDifferenceGrid> tabulate_half_difference(const Brdf& source, int budget, float theta_h_grading,
                                                    TableOptions options = {});

}  // namespace urushi
