#pragma once
// What a filled bed is: its height, how much of the casing it fills, and its
// per-axis labels (SPEC §5, step 2).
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

// Labels by stable particle id: bit a (a = 0, 1, 2 for x, y, z) is set for the
// beads above the median plane normal to axis a. Ties are broken by id, so
// both halves have the same count (the larger one when N is odd).
struct BedLabels {
  double median[3] = {0, 0, 0};  // m, the planes
  std::vector<std::uint8_t> bits;  // [id]
};
BedLabels label_by_median(const ParticleStore& particles);

}  // namespace blendem
