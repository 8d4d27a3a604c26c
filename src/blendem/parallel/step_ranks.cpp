#include "blendem/parallel/step_ranks.hpp"

#include <algorithm>

#include "blendem/integrate/step.hpp"
#include "blendem/neighbor/rebuild_and_resort.hpp"

namespace blendem {

void initialize_ranks(const Model& model, SplitState& split) {
  for (RankPart& part : split.ranks) initialize(model, part.state);
  link_ghosts(split);  // the first build re-sorts
  return_ghost_forces(split);
}

RankStepOutcome step_ranks(const Model& model, SplitState& split, const RankStepSettings& settings) {
  RankStepOutcome outcome;
  double moved = 0;  // over every rank's own beads: each bead is owned once
  for (RankPart& part : split.ranks) {
    const double moved_here = open_step(model, part.state);
    if (part.state.particles.owned() > 0) moved = std::max(moved, moved_here);  // an empty rank has no list: ∞
  }
  refresh_ghosts(split);
  if (moved > kRebuildDisplacementFraction * model.neighbor.skin) {
    // Every rank rebuilds: the beads go where their boxes now are.
    std::vector<PartRecords> parts;
    for (const RankPart& part : split.ranks) parts.push_back(records_of(part.state));
    const State whole = whole_of(parts);
    Decomposition cut = split.cut;
    std::vector<std::size_t> counts(cut.ranks(), 0);
    for (const Vec3& r : whole.particles.position) ++counts[owner_of(cut, r)];
    if (imbalance(counts) > settings.rebalance_above) {
      cut = bisect(whole.particles.position, split_domain(model, whole.particles), cut.ranks());
      outcome.rebalanced = true;
    }
    outcome.migrated = migrants(parts, whole, cut);
    split = split_state(model, whole, cut);
    for (RankPart& part : split.ranks) adopt(model, part.state);
    outcome.rebuilt = true;
  }
  for (RankPart& part : split.ranks) step_forces(model, part.state, moved);
  if (outcome.rebuilt) link_ghosts(split);  // the rebuild may have re-sorted
  return_ghost_forces(split);
  // The whole's deepest overlap, on which every rank counts the steps beyond the guard.
  double deepest = 0;
  for (const RankPart& part : split.ranks) deepest = std::max(deepest, deepest_overlap(part.state));
  for (RankPart& part : split.ranks) finish_step(model, part.state, deepest);
  return outcome;
}

}  // namespace blendem
