#pragma once
// The end of a step: the blocks' partial diagnostics and body loads summed in
// block order (the same on any thread count), and the guards that stop a run
// that has gone wrong (NaN, runaway speed, overlap too deep).
#include <cstdint>
#include <stdexcept>
#include <string>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// Thrown when a runtime guard trips (NaN, runaway speed, overlap too deep).
// The state is left as it was at the failing step, for the diagnostic.
struct StepFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// state.diagnostics and state.loads from the blocks' partials.
void gather_diagnostics(const Model& model, State& state);

// Throws StepFault, naming the particle, its partner and the limit, when a
// guard of model.guards trips on state.diagnostics and
// state.overlap_beyond_steps.
void check_guards(const Model& model, const State& state);

// A wall shape by its body and what it is, for messages: "wall 'blade' (its
// shape 3: a rod)".
std::string describe_wall_shape(const Model& model, std::uint32_t shape);

// After each step's forces: counts the steps in a row whose deepest overlap
// lies beyond guards.max_overlap (state.overlap_beyond_steps), keeps where
// the deepest contacts were (StepWorkspace::deepest_since_look and
// deepest_of_run), and says whether check_guards' overlap test will trip.
// `whole_deepest` (≥ 0): the deepest overlap of the whole, of which `state`
// is a rank's part (parallel/): the steps in a row are counted on it, so that
// every rank counts as one process would, and a rank's own deepest overlap
// beyond guards.max_overlap trips the guard when they have lasted too long.
bool note_overlaps(const Model& model, State& state, double whole_deepest = -1);

// The step's deepest overlap (a fraction of the smaller diameter) from the blocks' partials.
double deepest_overlap(const State& state);

}  // namespace blendem
