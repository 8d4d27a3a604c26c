#pragma once
// The particle–wall phase of the force evaluation: each bead against each
// shape of each body, in the body's frame (contact_kernels.hpp's
// wall_forces_of), skipping what the wall culling proves out of reach
// (wall_cull.hpp); each wall contact keeps its spring in one of the bead's
// wall slots (particles/particle_store.hpp).
#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// Adds the wall terms to the particles' forces and torques (after
// pair_forces, which set them), each body's load per block into
// StepWorkspace::block_loads and the wall contacts into the block diagnostics.
void wall_forces(const Model& model, State& state);

}  // namespace blendem
