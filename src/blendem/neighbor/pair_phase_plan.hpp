#pragma once
// The order in which the threads take the particle–particle blocks of a
// neighbor list (integrate/pair_phase.cpp's pair_forces), and what each must wait for.
#include "blendem/neighbor/verlet_list.hpp"

namespace blendem {

// Groups the list's blocks (kReduceBlock rows) into phases whose blocks add
// into disjoint particles, and fills the list's phase_start, phase_blocks,
// run_start, after and firsts. On a large list the phases hold runs of
// consecutive blocks (up to max_run), each taken whole by one thread in block
// order, so that a block finds the data its predecessor on the curve brought
// in; the runs of a phase add into disjoint particles. A function of the rows
// and their partners alone (not of the slices' layout, nor of the thread
// count), so that a list rebuilt from a checkpoint (set_rows) gets the same
// plan, and the sums into each particle come in the same order on any thread
// count.
// At most max_trials colourings are tried for each run length (1: block
// order alone, the plan before 2026-12-17).
inline constexpr unsigned kPlanTrials = 32;
inline constexpr std::size_t kPlanRunMax = 16;
void plan_phases(NeighborList& list, unsigned max_trials = kPlanTrials, std::size_t max_run = kPlanRunMax);

// How long `workers` threads would take over the blocks in phase order, each
// block started by the first thread free once the blocks it waits for are
// done, a block costing its listed pairs: in units of the ideal (all pairs
// over `workers`). What plan_phases minimises; exposed for its tests.
double planned_makespan(const NeighborList& list, unsigned workers);

}  // namespace blendem
