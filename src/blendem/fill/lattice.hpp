#pragma once
// Placing particles on a simple cubic lattice with a random jitter: the dense
// beds of the tests and of `blendem bench` (issue 6's reference bed).
#include <cstdint>
#include <random>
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

// The lattice's sites in the region (fcc: the occupied half), counted
// without building them.
std::uint64_t lattice_site_count(const LatticeSpec& spec);

// Calls `take(r)` for each centre in turn (jitter drawn in that order) until
// it returns false or `max_count` centres were taken. Centres fill x fastest,
// then z, then y (bottom layer first), so that a count below the region's
// capacity gives a flat bed.
template <class Take>
void for_each_lattice_site(const LatticeSpec& spec, Take&& take);

// All the centres, as for_each_lattice_site visits them.
std::vector<Vec3> lattice_positions(const LatticeSpec& spec);

namespace detail {
struct LatticeAxes {
  long nx = 0, ny = 0, nz = 0;
  double step = 0;
};
LatticeAxes lattice_axes(const LatticeSpec& spec);
}  // namespace detail

template <class Take>
void for_each_lattice_site(const LatticeSpec& spec, Take&& take) {
  const detail::LatticeAxes a = detail::lattice_axes(spec);
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> jitter(-spec.jitter, spec.jitter);
  std::size_t taken = 0;
  for (long y = 0; y < a.ny; ++y)
    for (long z = 0; z < a.nz; ++z)
      for (long x = 0; x < a.nx; ++x) {
        if (spec.max_count && taken == spec.max_count) return;
        if (spec.fcc && (x + y + z) % 2 != 0) continue;
        Vec3 r = spec.lo + Vec3{x * a.step, y * a.step, z * a.step};
        if (spec.jitter > 0) r += Vec3{jitter(rng), jitter(rng), jitter(rng)};
        if (!take(r)) return;
        ++taken;
      }
}

}  // namespace blendem
