#include "blendem/neighbor/rebuild_and_resort.hpp"

namespace blendem {

RebuildOutcome maintain_neighbors(ParticleStore& particles, CellGrid& grid, NeighborList& list, SpringCarry& carry,
                                  double skin, unsigned resort_every, std::uint64_t& rebuild_count, double moved,
                                  bool forces_follow, bool carried) {
  RebuildOutcome outcome;
  if (moved <= kRebuildDisplacementFraction * skin && list.built_at.size() == particles.size()) return outcome;
  outcome.rebuilt = true;
  grid.assign(particles.position);
  std::vector<std::uint32_t> old_index;
  if (resort_every > 0 && rebuild_count % resort_every == 0) {
    // Cell by cell along the Morton curve becomes the array order; afterwards
    // each cell's particles are a contiguous, increasing run.
    old_index = grid.morton_order();
    if (particles.ghosts > 0) {
      // The owned beads in Morton order, the ghosts after them as they were
      // (the exchange refers to them by index until the next rebuild).
      const std::size_t owned = particles.owned();
      std::size_t kept = 0;
      for (const std::uint32_t from : old_index)
        if (from < owned) old_index[kept++] = from;
      for (std::size_t g = owned; g < particles.size(); ++g) old_index[kept++] = static_cast<std::uint32_t>(g);
    }
    particles.apply_permutation(old_index);
    grid.assign(particles.position);
    outcome.resorted = true;
  }
  if (!carried) collect_springs(list, carry);
  GhostPairs own;  // a rank's part lists its own pairs alone
  if (particles.ghosts > 0) own = {particles.owned(), particles.id};
  build_neighbor_list(grid, particles.position, particles.radius, skin, old_index, carry, list, forces_follow, own);
  ++rebuild_count;
  return outcome;
}

}  // namespace blendem
