#pragma once
// Velocity Verlet's kicks and drift, block by block (kReduceBlock particles),
// each pass also measuring what the next phase needs: the drift the largest
// displacement since the list's build (the rebuild rule), the closing kick the
// fastest particle and any non-finite value (the guards).
#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// The opening half kick and the drift: v += ½Δt·(F/m + g), ω += ½Δt·T/I,
// x += Δt·v. Returns the largest displacement since the list was built, m
// (INFINITY when there is no list for these particles).
double kick_and_drift(const Model& model, State& state);

// The closing half kick, with the scan for NaN and the fastest particle of
// each block into the block diagnostics.
void kick_and_scan(const Model& model, State& state);

// The closing half kick of one step and the opening kick and drift of the
// next in one pass (bitwise the two above). A block whose kick finds a NaN or
// a speed over guards.max_speed is left at the end of its step and the
// function returns false: the caller then checks the guards. `moved` is
// kick_and_drift's result.
bool kick_scan_and_drift(const Model& model, State& state, double& moved);

// The scan alone (after initialize's force evaluation).
void scan_velocities(State& state);

}  // namespace blendem
