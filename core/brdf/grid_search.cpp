#include "core/brdf/grid_search.h"

#include <algorithm>

namespace urushi {

struct GridSearch::Pass {
  DirectionSet set;
  ErrorReference reference;
  std::vector<glm::vec3> coordinates;
};

GridSearch::GridSearch(const Brdf& source, TableOptions options, TableCoordinates coordinates, NodeDirections node_pair)
    : source_(source), options_(options), node_pair_(std::move(node_pair)) {
  auto make_pass = [&](int per_incidence) {
    auto pass = std::make_unique<Pass>();
    pass->set = training_directions(per_incidence);
    pass->reference = make_reference(source, pass->set);
    for (const DirectionPair& p : pass->set.pairs) pass->coordinates.push_back(coordinates(p));
    return pass;
  };
  coarse_ = make_pass(kCoarseTrainingPairsPerIncidence);
  full_ = make_pass(kTrainingPairsPerIncidence);
}

GridSearch::~GridSearch() = default;

double GridSearch::score(const Pass& pass, const GridShape& shape) const {
  const TableGrid grid(shape, options_, sample_grid(shape, source_, node_pair_));
  std::vector<Rgb> values;
  values.reserve(pass.coordinates.size());
  for (const glm::vec3& c : pass.coordinates) values.push_back(grid.lookup(c.x, c.y, c.z));
  return measure_error(values, pass.reference).rms;
}

std::vector<std::pair<double, std::size_t>> GridSearch::rank(std::span<const GridShape> shapes) const {
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = 0; i < shapes.size(); ++i) ranked.emplace_back(score(*coarse_, shapes[i]), i);
  std::sort(ranked.begin(), ranked.end());  // by error, then by index
  return ranked;
}

std::size_t GridSearch::choose(std::span<const GridShape> shapes) const {
  auto ranked = rank(shapes);
  ranked.resize(std::min<std::size_t>(ranked.size(), kFinalists));
  for (auto& [rms, i] : ranked) rms = score(*full_, shapes[i]);
  std::sort(ranked.begin(), ranked.end());
  return ranked.front().second;
}

std::span<const int> candidate_counts() {
  static constexpr int kCounts[] = {1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 28, 32};
  return kCounts;
}

}  // namespace urushi
