#pragma once
// The benchmark bed of issue 6, shared with the peer codes' figures: Table 1
// beads on a simple cubic lattice of 1.65 mm spacing filling a square box to
// 82.5 mm, each displaced by up to 0.07 mm, settled under gravity.
#include <string>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

struct ReferenceBed {
  Model model;          // Table 1, Δt = 1e-5 s, the box as one body of six planes
  State state;          // settled
  double box_side = 0;  // m
};

// Puts the settled positions and velocities of the snapshot `cache` (by id)
// into `particles`; false when there is no such file or it holds another count.
bool read_settled(const std::string& cache, ParticleStore& particles);

// Writes the settled `state` to `cache` (in `cache_dir`), and leaves in it the
// particles alone, as a fresh state the benchmark initialises.
void keep_settled(const std::string& cache_dir, const std::string& cache, State& state);

// The model for about `particles` beads (the box side is chosen for the count).
// `bidisperse`: Table 1 beads and beads of twice their diameter, eight small
// to one large by count (equal volumes), mixed at random on a lattice for the
// large ones.
ReferenceBed reference_bed_unsettled(std::size_t particles, bool bidisperse = false);

// The settled bed, from `cache_dir` when a settled copy is there, else settled
// now (with restitution 0.3 to come to rest sooner) and stored there.
// `log` receives one line per stage.
ReferenceBed reference_bed(std::size_t particles, const std::string& cache_dir, void (*log)(const std::string&),
                           bool bidisperse = false);

}  // namespace blendem
