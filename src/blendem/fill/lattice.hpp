#pragma once
// Placing particles on a simple cubic lattice with a random jitter: the dense
// beds of the tests and of `blendem bench` (issue 6's reference bed).
#include <cstdint>
#include <vector>

#include "blendem/core/vec3.hpp"

namespace blendem {

struct LatticeSpec {
  Vec3 lo, hi;            // m, region for the particle centres
  double spacing = 1.65e-3;  // m
  double jitter = 0.07e-3;   // m, each coordinate displaced uniformly by ±jitter
  std::size_t max_count = 0;  // 0: fill the region
  std::uint64_t seed = 1;
  bool fcc = false;  // face-centred cubic: `spacing` is the nearest neighbours' distance, 41% denser
};

// Centres fill x fastest, then z, then y (bottom layer first), so that a count
// below the region's capacity gives a flat bed.
std::vector<Vec3> lattice_positions(const LatticeSpec& spec);

}  // namespace blendem
