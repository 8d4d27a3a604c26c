#pragma once
// The particle–particle phase of the force evaluation: the half list's
// slices evaluated block by block (pair_slice.hpp), the blocks taken by the
// threads in the order of the list's plan (pair_phase_plan.hpp) so that the
// sums into each particle come in an order fixed by the list alone.
#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// Sets every particle's force and torque to its particle–particle terms
// (each particle block is zeroed by the first block that adds into it), and
// each block's contact counts and deepest contact into its diagnostics.
void pair_forces(const Model& model, State& state);

}  // namespace blendem
