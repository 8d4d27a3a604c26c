#include "blendem/analysis/mixing_index.hpp"

#include <omp.h>

#include <cmath>
#include <stdexcept>

#include "blendem/core/constants.hpp"

namespace blendem {

double cell_side_from_ratio(double ratio, double diameter) { return std::cbrt(ratio) * diameter; }

CellGridDims dims_of(const CellSampling& s) {
  if (!(s.side > 0) || !(s.diameter > 0)) throw std::invalid_argument("cell_indices: side and diameter must be > 0");
  const Vec3 extent = s.hi - s.lo;
  return {static_cast<long>(std::ceil(extent.x / s.side)), static_cast<long>(std::ceil(extent.y / s.side)),
          static_cast<long>(std::ceil(extent.z / s.side))};
}

CellCounts count_cells(const std::vector<Vec3>& positions, const std::vector<std::uint8_t>& labels, int labellings,
                       const CellSampling& s) {
  if (positions.size() != labels.size()) throw std::invalid_argument("cell_indices: one label per bead");
  const CellGridDims g = dims_of(s);
  CellCounts out;
  out.cells_total = static_cast<std::size_t>(g.nx * g.ny * g.nz);
  const std::size_t cells = out.cells_total, n = positions.size();
  // Per thread: [count, count_b0, count_b1, count_b2] × cells, summed after.
  std::vector<std::vector<std::uint32_t>> partial;
  std::vector<std::size_t> totals;
#pragma omp parallel
  {
#pragma omp single
    {
      partial.resize(static_cast<std::size_t>(omp_get_num_threads()));
      totals.assign(4 * partial.size(), 0);
    }
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    std::vector<std::uint32_t>& local = partial[t];
    local.assign(4 * cells, 0);
    std::size_t all = 0, b[3] = {0, 0, 0};
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
      const Vec3 q = positions[i] - s.lo;
      const long cx = static_cast<long>(std::floor(q.x / s.side)), cy = static_cast<long>(std::floor(q.y / s.side));
      const long cz = static_cast<long>(std::floor(q.z / s.side));
      if (cx < 0 || cy < 0 || cz < 0 || cx >= g.nx || cy >= g.ny || cz >= g.nz) continue;
      const std::size_t c = static_cast<std::size_t>((cz * g.ny + cy) * g.nx + cx);
      ++local[c];
      ++all;
      for (int a = 0; a < labellings; ++a)
        if ((labels[i] >> a) & 1) ++local[(1 + a) * cells + c], ++b[a];
    }
    totals[4 * t] = all;
    for (int a = 0; a < 3; ++a) totals[4 * t + 1 + a] = b[a];
  }
  out.count.assign(cells, 0);
  for (int a = 0; a < labellings; ++a) out.count_b[a].assign(cells, 0);
  for (std::size_t t = 0; t < partial.size(); ++t) {
    for (std::size_t c = 0; c < cells; ++c) out.count[c] += partial[t][c];
    for (int a = 0; a < labellings; ++a)
      for (std::size_t c = 0; c < cells; ++c) out.count_b[a][c] += partial[t][(1 + a) * cells + c];
    out.n_all += totals[4 * t];
    for (int a = 0; a < 3; ++a) out.n_b[a] += totals[4 * t + 1 + a];
  }
  return out;
}

CellIndices indices_from_counts(const CellCounts& counts, int a, const CellSampling& s) {
  CellIndices r;
  // Undefined until there are labels of both types in at least two kept cells.
  r.lacey = r.lacey_std_error = r.kramer = r.ashton_valentin = r.rsd = NAN;
  r.cells_total = counts.cells_total;
  const std::size_t n_all = counts.n_all, n_b = counts.n_b[a];
  if (n_all == 0 || n_b == 0 || n_b == n_all) return r;  // nothing to mix
  const double close_packed = s.packing * s.side * s.side * s.side / (kPi * s.diameter * s.diameter * s.diameter / 6);
  const double keep = s.keep_fraction * close_packed;
  r.y = static_cast<double>(n_b) / n_all;
  double sum_sq = 0, beads = 0;
  const std::vector<std::uint32_t>& count = counts.count;
  const std::vector<std::uint32_t>& count_b = counts.count_b[a];
  for (std::size_t c = 0; c < r.cells_total; ++c) {
    if (count[c] == 0 || count[c] < keep) continue;
    const double yi = static_cast<double>(count_b[c]) / count[c];
    sum_sq += (yi - r.y) * (yi - r.y);
    beads += count[c];
    ++r.cells_kept;
  }
  finish_indices(r, sum_sq, beads);
  return r;
}

void finish_indices(CellIndices& r, double sum_sq, double beads) {
  if (r.cells_kept < 2) return;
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
  r.ashton_valentin = r.sigma2 > 0
                          ? (std::log(r.sigma0_2) - std::log(r.sigma2)) / (std::log(r.sigma0_2) - std::log(r.sigmar_2))
                          : NAN;  // no variance between cells: undefined
  r.rsd = std::sqrt(r.sigma2) / r.y;
}

CellIndices cell_indices(const std::vector<Vec3>& positions, const std::vector<bool>& is_b, const CellSampling& s) {
  if (positions.size() != is_b.size()) throw std::invalid_argument("cell_indices: one label per bead");
  std::vector<std::uint8_t> labels(is_b.size());
  for (std::size_t i = 0; i < is_b.size(); ++i) labels[i] = is_b[i] ? 1 : 0;
  return indices_from_counts(count_cells(positions, labels, 1, s), 0, s);
}

double unlike_contact_index(const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                            const std::vector<bool>& is_b) {
  std::size_t n_b = 0;
  for (bool b : is_b) n_b += b;
  const double y = is_b.empty() ? 0 : static_cast<double>(n_b) / is_b.size();
  std::uint64_t unlike = 0;
  for (const auto& [i, j] : pairs) unlike += is_b[i] != is_b[j];
  return unlike_contact_index(unlike, pairs.size(), y);
}

double unlike_contact_index(std::uint64_t unlike, std::uint64_t contacts, double y) {
  if (contacts == 0 || y == 0 || y == 1) return 0;
  return static_cast<double>(unlike) / contacts / (2 * y * (1 - y));
}

}  // namespace blendem
