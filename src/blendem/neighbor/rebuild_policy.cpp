#include "blendem/neighbor/rebuild_policy.hpp"

#include <numeric>

namespace blendem {

RebuildOutcome maintain_neighbors(ParticleStore& particles, CellGrid& grid, NeighborList& list, SpringCarry& carry,
                                  double skin, unsigned resort_every, std::uint64_t& rebuild_count, double moved,
                                  bool forces_follow) {
  RebuildOutcome outcome;
  if (moved <= 0.5 * skin && list.built_at.size() == particles.size()) return outcome;
  outcome.rebuilt = true;
  grid.assign(particles.position);
  std::vector<std::uint32_t> old_index;
  if (resort_every > 0 && rebuild_count % resort_every == 0) {
    // The grid's cell-by-cell order becomes the array order; afterwards each
    // cell's particles are a contiguous, increasing run.
    old_index = grid.particles;
    particles.apply_permutation(old_index);
    std::iota(grid.particles.begin(), grid.particles.end(), 0u);
    std::vector<std::uint32_t> cell_of(grid.cell_of.size());
    for (std::size_t i = 0; i < old_index.size(); ++i) cell_of[i] = grid.cell_of[old_index[i]];
    grid.cell_of.swap(cell_of);
    outcome.resorted = true;
  }
  collect_springs(list, carry);
  build_neighbor_list(grid, particles.position, particles.radius, skin, old_index, carry, list, forces_follow);
  ++rebuild_count;
  return outcome;
}

}  // namespace blendem
