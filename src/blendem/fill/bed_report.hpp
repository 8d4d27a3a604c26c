#pragma once
// What a filled bed is: its height and how much of the casing it fills.
#include <cstdint>
#include <vector>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

struct BedReport {
  double bed_height = 0;       // m: 99% of the beads' tops lie below
  double free_volume = 0;      // m³ of the container not taken by walls
  double fill_fraction = 0;    // free volume below the bed height / free volume
  double solids_fraction = 0;  // beads' volume / free volume below the bed height
};

// Free volume sampled on a grid of `sample_spacing` (m) over the first
// container body's bounds (the domain when there is none).
BedReport bed_report(const Model& model, const State& state, double sample_spacing);

}  // namespace blendem
