#include "blendem/fill/lattice.hpp"

#include <cmath>

namespace blendem {

namespace detail {

LatticeAxes lattice_axes(const LatticeSpec& spec) {
  const Vec3 extent = spec.hi - spec.lo;
  // FCC: layers half a cube apart, each a checkerboard of the half-cube grid.
  LatticeAxes a;
  a.step = spec.fcc ? spec.spacing / std::sqrt(2.0) : spec.spacing;
  // The small allowance keeps a region that is an exact multiple of the spacing
  // from losing its last row to rounding.
  const auto count_along = [&](double e) {
    return e < 0 ? 0L : static_cast<long>(std::floor(e / a.step + 1e-9)) + 1;
  };
  a.nx = count_along(extent.x), a.ny = count_along(extent.y), a.nz = count_along(extent.z);
  return a;
}

}  // namespace detail

std::uint64_t lattice_site_count(const LatticeSpec& spec) {
  const detail::LatticeAxes a = detail::lattice_axes(spec);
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
