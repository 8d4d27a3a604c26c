#include "blendem/fill/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace blendem {

namespace detail {

constexpr double kMaxSitesAlongAxis = 1e12;

LatticeAxes lattice_axes(const LatticeSpec& spec) {
  const Vec3 extent = spec.hi - spec.lo;
  // FCC: layers half a cube apart, each a checkerboard of the half-cube grid.
  LatticeAxes a;
  a.step = spec.fcc ? spec.spacing / std::sqrt(2.0) : spec.spacing;
  // The small allowance keeps a region that is an exact multiple of the spacing
  // from losing its last row to rounding.
  // Saturated far beyond any lattice that is placed (kMaxLatticeSites): a
  // region of absurd size gets a count that the case refuses, not an overflow.
  const auto count_along = [&](double e) {
    if (!(e >= 0)) return 0L;
    return static_cast<long>(std::min(std::floor(e / a.step + 1e-9) + 1, kMaxSitesAlongAxis));
  };
  a.nx = count_along(extent.x), a.ny = count_along(extent.y), a.nz = count_along(extent.z);
  return a;
}

}  // namespace detail

std::uint64_t lattice_site_count(const LatticeSpec& spec) {
  const detail::LatticeAxes a = detail::lattice_axes(spec);
  const double sites = static_cast<double>(a.nx) * static_cast<double>(a.ny) * static_cast<double>(a.nz);
  if (sites >= 1e19) return std::numeric_limits<std::uint64_t>::max();
  const auto n = static_cast<std::uint64_t>(a.nx) * static_cast<std::uint64_t>(a.ny) * static_cast<std::uint64_t>(a.nz);
  // fcc: the sites with x + y + z even, the larger half.
  return spec.fcc ? (n + 1) / 2 : n;
}

std::vector<Vec3> lattice_positions(const LatticeSpec& spec) {
  std::vector<Vec3> out;
  const std::uint64_t sites = lattice_site_count(spec);
  out.reserve(spec.max_count ? std::min<std::uint64_t>(spec.max_count, sites) : sites);
  for_each_lattice_site(spec, [&](Vec3 r) {
    out.push_back(r);
    return true;
  });
  return out;
}

}  // namespace blendem
