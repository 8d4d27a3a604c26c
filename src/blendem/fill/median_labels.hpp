#pragma once
// The per-axis labels of a filled bed (SPEC §5, step 2): which half of the
// bed each bead starts in, along x, y and z.
#include <cstdint>
#include <vector>

#include "blendem/particles/particle_store.hpp"

namespace blendem {

// Labels by stable particle id: bit a (a = 0, 1, 2 for x, y, z) is set for the
// beads above the median plane normal to axis a. Ties are broken by id, so
// both halves have the same count (the larger one when N is odd).
struct BedLabels {
  double median[3] = {0, 0, 0};  // m, the planes
  std::vector<std::uint8_t> bits;  // [id]
};
BedLabels label_by_median(const ParticleStore& particles);

}  // namespace blendem
