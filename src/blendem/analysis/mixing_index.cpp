#include "blendem/analysis/mixing_index.hpp"

#include <cmath>
#include <stdexcept>

#include "blendem/core/constants.hpp"

namespace blendem {

double cell_side_from_ratio(double ratio, double diameter) { return std::cbrt(ratio) * diameter; }

CellIndices cell_indices(const std::vector<Vec3>& positions, const std::vector<bool>& is_b, const CellSampling& s) {
  if (positions.size() != is_b.size()) throw std::invalid_argument("cell_indices: one label per bead");
  if (!(s.side > 0) || !(s.diameter > 0)) throw std::invalid_argument("cell_indices: side and diameter must be > 0");
  const Vec3 extent = s.hi - s.lo;
  const long nx = static_cast<long>(std::ceil(extent.x / s.side)), ny = static_cast<long>(std::ceil(extent.y / s.side));
  const long nz = static_cast<long>(std::ceil(extent.z / s.side));
  CellIndices r;
  // Undefined until there are labels of both types in at least two kept cells.
  r.lacey = r.lacey_std_error = r.kramer = r.ashton_valentin = r.rsd = NAN;
  r.cells_total = static_cast<std::size_t>(nx * ny * nz);
  std::vector<std::uint32_t> count(r.cells_total, 0), count_b(r.cells_total, 0);
  std::size_t n_all = 0, n_b = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Vec3 q = positions[i] - s.lo;
    const long cx = static_cast<long>(std::floor(q.x / s.side)), cy = static_cast<long>(std::floor(q.y / s.side));
    const long cz = static_cast<long>(std::floor(q.z / s.side));
    if (cx < 0 || cy < 0 || cz < 0 || cx >= nx || cy >= ny || cz >= nz) continue;
    const std::size_t c = static_cast<std::size_t>((cz * ny + cy) * nx + cx);
    ++count[c];
    ++n_all;
    if (is_b[i]) ++count_b[c], ++n_b;
  }
  if (n_all == 0 || n_b == 0 || n_b == n_all) return r;  // nothing to mix
  const double close_packed = s.packing * s.side * s.side * s.side / (kPi * s.diameter * s.diameter * s.diameter / 6);
  const double keep = s.keep_fraction * close_packed;
  r.y = static_cast<double>(n_b) / n_all;
  double sum_sq = 0, beads = 0;
  for (std::size_t c = 0; c < r.cells_total; ++c) {
    if (count[c] == 0 || count[c] < keep) continue;
    const double yi = static_cast<double>(count_b[c]) / count[c];
    sum_sq += (yi - r.y) * (yi - r.y);
    beads += count[c];
    ++r.cells_kept;
  }
  if (r.cells_kept < 2) return r;
  const double n = static_cast<double>(r.cells_kept);
  r.sigma2 = sum_sq / n;
  r.sigma0_2 = r.y * (1 - r.y);
  r.n_rand = beads / n;
  r.sigmar_2 = r.sigma0_2 / r.n_rand;
  r.sigma2_std_error = r.sigma2 * std::sqrt(2 / (n - 1));
  const double span = r.sigma0_2 - r.sigmar_2;
  r.lacey = (r.sigma0_2 - r.sigma2) / span;
  r.lacey_std_error = r.sigma2_std_error / span;
  r.kramer = (std::sqrt(r.sigma0_2) - std::sqrt(r.sigma2)) / (std::sqrt(r.sigma0_2) - std::sqrt(r.sigmar_2));
  r.ashton_valentin = r.sigma2 > 0 ? (std::log(r.sigma0_2) - std::log(r.sigma2)) /
                                         (std::log(r.sigma0_2) - std::log(r.sigmar_2))
                                   : NAN;  // no variance between cells: undefined
  r.rsd = std::sqrt(r.sigma2) / r.y;
  return r;
}

double unlike_contact_index(const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                            const std::vector<bool>& is_b) {
  std::size_t n_b = 0;
  for (bool b : is_b) n_b += b;
  const double y = is_b.empty() ? 0 : static_cast<double>(n_b) / is_b.size();
  if (pairs.empty() || y == 0 || y == 1) return 0;
  std::size_t unlike = 0;
  for (const auto& [i, j] : pairs) unlike += is_b[i] != is_b[j];
  return static_cast<double>(unlike) / pairs.size() / (2 * y * (1 - y));
}

}  // namespace blendem
