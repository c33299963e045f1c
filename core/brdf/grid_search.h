// The search behind every tabulate(): which of a list of candidate grid shapes (table_grid.h) gives the
// table with the lowest RMS relative error on the training directions (table_error.h), which are disjoint
// from the validation directions every report measures on.
//
// A search is made for one source BRDF and one way of placing tables on direction pairs: `coordinates` maps
// a pair to the grid's three coordinates, `node_pair` a node's coordinates back to the directions it is
// evaluated at (sample_grid). It builds and samples each candidate's grid in full, and measures it in two
// passes: rank() on a coarse training set (kCoarseTrainingPairsPerIncidence pairs per incidence), choose() by
// ranking so and then measuring the kFinalists best again on the full set. The reference values of both sets
// are computed once, when the search is made. Ties go to the earlier candidate, so the choice is
// deterministic.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/brdf/brdf.h"
#include "core/brdf/table_error.h"
#include "core/brdf/table_grid.h"

namespace urushi {

// The node counts that the budget searches of tabulate() try for all but one axis (which takes what the
// budget leaves), a roughly geometric series.
std::span<const int> candidate_counts();

inline constexpr int kCoarseTrainingPairsPerIncidence = 80;
inline constexpr int kFinalists = 8;
using TableCoordinates = std::function<glm::vec3(const DirectionPair&)>;   // a pair's coordinates in the axes' units
using NodeDirections = std::function<DirectionPair(float, float, float)>;  // a node's directions (sample_grid)

class GridSearch {
 public:
  GridSearch(const Brdf& source, TableOptions options, TableCoordinates coordinates, NodeDirections node_pair);
  ~GridSearch();
  GridSearch(const GridSearch&) = delete;
  GridSearch& operator=(const GridSearch&) = delete;

  // (coarse RMS, index into shapes) of every candidate, best first.
  std::vector<std::pair<double, std::size_t>> rank(std::span<const GridShape> shapes) const;
  // The index of the best candidate.
  std::size_t choose(std::span<const GridShape> shapes) const;

 private:
  struct Pass;
  double score(const Pass& pass, const GridShape& shape) const;

  const Brdf& source_;
  TableOptions options_;
  NodeDirections node_pair_;
  std::unique_ptr<Pass> coarse_, full_;
};

}  // namespace urushi
