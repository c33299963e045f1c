// The paper's BRDF table (§3.1, Fig. 3): an isotropic BRDF tabulated in a spherical coordinate system whose
// polar axis is the specular direction s = mirror(ωi), so that the sharp peak of a directional-diffuse BRDF
// sits at the pole, where the grid is dense:
//
//   f(ψi; θ, φ)   ψi  the incidence angle of ωi from the normal n,
//                 θ   the angle between ωo and s,
//                 φ   the azimuth of ωo about s, measured from t = the component of n perpendicular to s
//                     (normalised): φ = 0 leans from s towards the normal, φ = π towards the horizon on the
//                     far side; b = s × t is perpendicular to the plane of incidence. An isotropic BRDF is
//                     symmetric about the plane of incidence, f(ψ; θ, φ) = f(ψ; θ, −φ), so φ is folded to
//                     [0, π]. At ψi = 0, t is the direction of ωi's (vanishing) horizontal part, or x; f does
//                     not depend on φ there.
//
// The grid: ψ_j uniform on [0, π/2], either at the centres of Nψ equal cells, (j + ½)·90°/Nψ, or with nodes
// on both ends, j·90°/(Nψ − 1); θ_k = θmax·(k/(Nθ−1))^γ graded towards the pole (γ = 1 uniform), constant
// past θmax; φ_l uniform on [0, π]. It is a TableGrid (table_grid.h), whose interpolation — Catmull–Rom on
// log f by default — every lookup goes through: eval() finds (ψ, θ, φ) of a pair and looks them up.
// tabulate() chooses Nψ, Nθ, Nφ, γ and the ψ placement within a budget of entries by the error on the
// training directions (GridSearch, grid_search.h). Centred ψ nodes never sample grazing incidence itself,
// where Cook–Torrance's V-cavity model diverges as 1/cos²ψ at the specular direction; nodes on the ends cover
// ψ near 0 and 90° better for the Lafortune lobes. table_file.h stores a table as text.
//
// Nodes below the horizon. A node whose ωo is below the horizon holds the value at the same (θ, φ) and the
// largest incidence ψ* < ψ at which that ωo is still (just) above it — the lobe's own continuation, since in
// the specular frame the lobe hardly changes shape with ψ. Nodes that no incidence shows (θ > π/2 on the far
// side) hold the value at the nearest direction just above the horizon (z = kHorizonZ), as sample_grid()
// gives every node left below it. Measured on gold-metallic-paint2 at 5000 entries, validation RMS / max:
// 0.07 % / 0.7 % this way, 4 % / 250 % with every node moved to its nearest direction above the horizon (at
// grazing ψ that direction is near s, so the peak leaks into the cells of the next ψ row), and worse still
// moving nodes along their meridian of constant φ (the peak leaks across φ).
#pragma once

#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/brdf/brdf.h"
#include "core/brdf/table_error.h"
#include "core/brdf/table_grid.h"

namespace urushi {

// Coordinates of the specular frame (above) of a pair of directions above the horizon.
struct SpecularFrameCoordinates {
  float psi;    // ψi, [0, π/2]
  float theta;  // θ, [0, π]
  float phi;    // φ folded, [0, π]
};
SpecularFrameCoordinates specular_frame_coordinates(const glm::vec3& wi, const glm::vec3& wo);

// The pair with those coordinates, ωi in the xz-plane (azimuth 0). ωo may be below the horizon.
DirectionPair specular_frame_directions(float psi, float theta, float phi);
// The directions at which a node of the table is evaluated: its own, or, when ωo is below the horizon, the
// same (θ, φ) at the largest incidence ψ* < ψ that still shows it (ωo just above the horizon); see the header
// comment.
DirectionPair specular_frame_node_pair(float psi, float theta, float phi);

struct SpecularFrameLayout {
  int n_psi = 8;
  int n_theta = 16;
  int n_phi = 4;
  float theta_max = 3.14159265f;  // θ of the last node; the table is constant in θ beyond it
  float theta_grading = 2.0f;     // γ
  bool psi_centred = true;        // ψ nodes at cell centres, (j + ½)·90°/Nψ, or on both ends, j·90°/(Nψ − 1)
  TableOptions options;
  int entries() const { return n_psi * n_theta * n_phi; }
};

class SpecularFrameTable final : public Brdf {
 public:
  // Tabulates `source` on the layout's nodes.
  static SpecularFrameTable build(const Brdf& source, const SpecularFrameLayout& layout);
  // A table from stored entries (ψ-major, then θ, then φ fastest), as read_table() makes them.
  SpecularFrameTable(const SpecularFrameLayout& layout, std::vector<Rgb> entries, std::string source_name);

  Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override;
  std::string name() const override;

  const SpecularFrameLayout& layout() const { return layout_; }
  const std::string& source_name() const { return source_name_; }
  const std::vector<Rgb>& entries() const { return grid_.entries(); }
  Rgb entry(int i_psi, int i_theta, int i_phi) const { return entries()[grid_.index(i_psi, i_theta, i_phi)]; }
  // The coordinates (ψ, θ, φ) of a node, as the axes define them (before any move above the horizon).
  SpecularFrameCoordinates node(int i_psi, int i_theta, int i_phi) const;
  // The directions at which the node's entry was evaluated: the node's own, or the nearest above the horizon.
  DirectionPair node_directions(int i_psi, int i_theta, int i_phi) const;

  static GridShape grid_shape(const SpecularFrameLayout& layout);

 private:
  SpecularFrameLayout layout_;
  TableGrid grid_;
  std::string source_name_;
};

// The best specular-frame table of at most `budget` RGB entries (16 ≤ budget ≤ 10^6), by RMS relative error
// on the training directions (GridSearch): every Nψ and Nφ of candidate_counts() with Nθ what the budget
// leaves (at least 3), ranked at γ ∈ {1, 2.5} with ψ centred or on the ends; then γ ∈ {1, 1.5, 2, 2.5, 3, 4}
// for the six best splits. θmax = π/2 (docs/brdf.md says why).
Result<SpecularFrameTable> tabulate(const Brdf& source, int budget, TableOptions options = {});

}  // namespace urushi
