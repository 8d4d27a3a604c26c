#pragma once
// The neighbor list kept up: when to rebuild it, and the re-sort of the
// particles by cell that every `resort_every`-th rebuild does first.
// The list is rebuilt when some particle has moved more than half the skin
// since the last build (then no pair can have come into contact unseen).
#include <cstdint>

#include "blendem/neighbor/cell_grid.hpp"
#include "blendem/neighbor/verlet_list.hpp"
#include "blendem/particles/particle_store.hpp"

namespace blendem {

// The rebuild rule: the list is rebuilt once some particle has moved more
// than this fraction of the skin since its build. The wall culling's bound
// (integrate/wall_cull.cpp) rests on it too.
inline constexpr double kRebuildDisplacementFraction = 0.5;

struct RebuildOutcome {
  bool rebuilt = false;
  bool resorted = false;
};

// Rebuilds `list` in place if needed, its live springs carried over through
// `carry`: when some particle has moved more than
// kRebuildDisplacementFraction of the skin since the build
// (`moved`, the largest displacement: the drift measures it as it moves the
// particles; INFINITY forces a rebuild). `rebuild_count` counts the rebuilds
// so far and decides the re-sorts. `forces_follow`: the forces are evaluated
// next at these positions (build_neighbor_list's touching_only).
// `carried`: `carry` already holds the springs, by the particles' present
// indices (a rank's part put together elsewhere, parallel/), and `list` none.
RebuildOutcome maintain_neighbors(ParticleStore& particles, CellGrid& grid, NeighborList& list, SpringCarry& carry,
                                  double skin, unsigned resort_every, std::uint64_t& rebuild_count, double moved,
                                  bool forces_follow = false, bool carried = false);

}  // namespace blendem
