#pragma once
// Wall culling: a bead that was far from a body at the list's build cannot
// have come into its reach while it has moved less than the rebuild rule
// allows (kRebuildDisplacementFraction of the skin) and the body has turned
// less than the bead's budget. The bound is exact, so culling changes no
// result; it spares the wall phase most bead–body tests of a bed.
#include <cstddef>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// Each body's slack for its grids (√3 · spacing: the interpolant between the
// stored bricks and the constant free tiles), once per initialize or resume.
void prepare_wall_culling(const Model& model, State& state);

// For each bead and body, at the positions and poses of now (a list build, or
// a resume): the turn of the body, in radians from its angle now, within
// which the bead stays out of its reach (StepWorkspace::cull_budget); and the
// floors of the tiles and blocks that the wall phase skips on.
void measure_cull_budget(const Model& model, State& state);

// Whether bead i is out of reach of body k this step; `turned[k]` is the
// body's turn since the budgets were measured.
inline bool culled(const State& state, const double* turned, bool cull, std::size_t i, std::size_t k,
                   std::size_t bodies) {
  return cull && turned[k] < state.work.cull_budget[i * bodies + k];
}

}  // namespace blendem
