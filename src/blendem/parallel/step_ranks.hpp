#pragma once
// The ranks of a split state stepped in lockstep in one process, as MPI ranks
// will step: each rank's half kick and drift, the ghosts' exchange, the list
// rebuilt on every rank together when a bead of any rank has moved far enough
// (then the beads migrate to the ranks whose boxes hold them, with their
// springs and wall slots, and the ghosts are taken afresh; the cuts are made
// again when the counts have drifted apart), the forces, the ghosts' forces
// back to their owners, the closing half kick.
#include <cstddef>

#include "blendem/parallel/split_state.hpp"

namespace blendem {

struct RankStepSettings {
  // The cuts are made again at a rebuild when the largest rank holds more
  // than this over the mean (assumed: a tenth, as LAMMPS's balance examples).
  double rebalance_above = 1.1;
};

struct RankStepOutcome {
  bool rebuilt = false;
  bool rebalanced = false;
  std::size_t migrated = 0;  // beads that changed rank at the rebuild
};

RankStepOutcome step_ranks(const Model& model, SplitState& split, const RankStepSettings& settings = {});

// Sets each rank up for its first step (its list built, its forces evaluated):
// what initialize() is to one process.
void initialize_ranks(const Model& model, SplitState& split);

}  // namespace blendem
