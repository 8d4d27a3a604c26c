#include "blendem/fill/lattice.hpp"

#include <cmath>
#include <random>

namespace blendem {

std::vector<Vec3> lattice_positions(const LatticeSpec& spec) {
  const Vec3 extent = spec.hi - spec.lo;
  // The small allowance keeps a region that is an exact multiple of the spacing
  // from losing its last row to rounding.
  const auto count_along = [&](double e) {
    return e < 0 ? 0L : static_cast<long>(std::floor(e / spec.spacing + 1e-9)) + 1;
  };
  // FCC: layers half a cube apart, each a checkerboard of the half-cube grid.
  const double step = spec.fcc ? spec.spacing / std::sqrt(2.0) : spec.spacing;
  const auto count_fcc = [&](double e) { return e < 0 ? 0L : static_cast<long>(std::floor(e / step + 1e-9)) + 1; };
  const long nx = spec.fcc ? count_fcc(extent.x) : count_along(extent.x);
  const long ny = spec.fcc ? count_fcc(extent.y) : count_along(extent.y);
  const long nz = spec.fcc ? count_fcc(extent.z) : count_along(extent.z);
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> jitter(-spec.jitter, spec.jitter);
  std::vector<Vec3> out;
  const std::size_t capacity = static_cast<std::size_t>(nx * ny * nz);
  out.reserve(spec.max_count ? std::min(spec.max_count, capacity) : capacity);
  for (long y = 0; y < ny; ++y)
    for (long z = 0; z < nz; ++z)
      for (long x = 0; x < nx; ++x) {
        if (spec.max_count && out.size() == spec.max_count) return out;
        if (spec.fcc && (x + y + z) % 2 != 0) continue;
        Vec3 r = spec.lo + Vec3{x * step, y * step, z * step};
        if (spec.jitter > 0) r += Vec3{jitter(rng), jitter(rng), jitter(rng)};
        out.push_back(r);
      }
  return out;
}

}  // namespace blendem
