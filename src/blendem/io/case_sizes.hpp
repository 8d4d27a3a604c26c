#pragma once
// [particles.size] of a case file: the beads' size distribution, every key
// checked (cases/reference.toml lists them).
#include "blendem/io/case_table.hpp"
#include "blendem/particles/size_distribution.hpp"

namespace blendem {

SizeDistribution read_size_distribution(CaseTable& t);

// (E[d³])^(1/3) of the distribution, m: the diameter of the mean bead volume.
double expected_volume_mean_diameter(const SizeDistribution& size);

}  // namespace blendem
