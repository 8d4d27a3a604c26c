#pragma once
// One time step, and the set-up before the first one.
#include <cstdint>

#include "blendem/integrate/guards.hpp"  // StepFault
#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// Checks the model against the state, sizes the scratch, builds the neighbor
// list and evaluates the forces at the current time, so that `step` can start.
void initialize(const Model& model, State& state);

// Sets up the scratch of a state read from a checkpoint, without touching what
// the checkpoint restored (no rebuild, no force evaluation), so that the next
// step is exactly the one the interrupted run would have taken.
void resume(const Model& model, State& state);

// Advances the state by model.time_step with velocity Verlet:
// half kick, drift, (rebuild), forces, half kick, checks.
void step(const Model& model, State& state);

// `steps` steps, bitwise the same as as many calls of step(), with the
// closing half kick of each and the opening half kick and drift of the next
// in one pass over the particles (one pass of memory fewer a step). Between
// its first and last step nothing may read the state: the diagnostics and
// body loads are those of the last step. When a guard trips, the particle its
// message names is at the failing step, as with step(), but other particles
// may have taken the next step's drift.
void advance(const Model& model, State& state, std::uint64_t steps);

// One step in two halves, for a caller that acts between the drift and the
// forces (the ranks' exchange of ghosts, parallel/): open_step is the opening
// half kick and the drift, and returns the largest displacement of a bead
// since the list's build (INFINITY without a list); close_step is the rest
// (clock, the list rebuilt when `moved` asks for it, forces, closing half
// kick, guards). open_step then close_step with its result is step() bit for bit.
double open_step(const Model& model, State& state);
void close_step(const Model& model, State& state, double moved);
// close_step in two, for a caller that acts between the forces and the
// closing kick (the ranks' return of their ghosts' forces to the owners):
// step_forces is the clock, the list and the forces; finish_step the kick and
// the guards (`whole_deepest`: note_overlaps's, for a rank's part).
void step_forces(const Model& model, State& state, double moved);
void finish_step(const Model& model, State& state, double whole_deepest = -1);

// Sets up the workspace of a state whose beads and springs were put
// together elsewhere (a rank's part of a split state, parallel/), keeping
// its histories as they are; the list is rebuilt by the next close_step.
// `springs_in_carry`: its springs are in state.work.spring_carry (by its
// beads' indices, each pair once from its lower index), not in its list.
void adopt(const Model& model, State& state, bool springs_in_carry = false);

// Rebuilds the neighbor list now, carrying its springs over, with what depends
// on it (the walls' cull budgets). `bench` uses it so that the spring carry has
// its working size when the memory is counted.
void rebuild_neighbors(const Model& model, State& state);

// The force evaluation alone (pairs then walls) at the current positions.
void compute_forces(const Model& model, State& state);

// Kinetic energy (translation + rotation), J; the same on any thread count.
double kinetic_energy(const State& state);

}  // namespace blendem
