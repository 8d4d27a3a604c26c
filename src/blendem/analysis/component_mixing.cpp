#include "blendem/analysis/component_mixing.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "blendem/core/constants.hpp"

namespace blendem {

ComponentCells count_component_cells(const std::vector<Vec3>& positions, const std::vector<double>& radius,
                                     const std::vector<std::uint16_t>& type, std::size_t components,
                                     const CellSampling& s) {
  const std::size_t n = positions.size();
  if (radius.size() != n || type.size() != n) throw std::invalid_argument("component cells: one radius and type a bead");
  const CellGridDims g = dims_of(s);
  const long nx = g.nx, ny = g.ny, nz = g.nz;
  ComponentCells out;
  out.cells_total = static_cast<std::size_t>(nx * ny * nz);
  out.components = components;
  const std::size_t cells = out.cells_total;
  double r_max = 0;
  for (double r : radius) r_max = std::max(r_max, r);
  const double quantum = r_max > 0 ? 4294967296.0 / (r_max * r_max * r_max) : 0;  // 2³² for the largest bead
  out.quantum = quantum;
  // Per thread: [count | volume | volume per component] × cells.
  std::vector<std::vector<std::uint64_t>> partial;
#pragma omp parallel
  {
#pragma omp single
    partial.resize(static_cast<std::size_t>(omp_get_num_threads()));
    std::vector<std::uint64_t>& local = partial[static_cast<std::size_t>(omp_get_thread_num())];
    local.assign((2 + components) * cells, 0);
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
      const Vec3 q = positions[i] - s.lo;
      const long cx = static_cast<long>(std::floor(q.x / s.side)), cy = static_cast<long>(std::floor(q.y / s.side));
      const long cz = static_cast<long>(std::floor(q.z / s.side));
      if (cx < 0 || cy < 0 || cz < 0 || cx >= nx || cy >= ny || cz >= nz || type[i] >= components) continue;
      const std::size_t c = static_cast<std::size_t>((cz * ny + cy) * nx + cx);
      const std::uint64_t v = static_cast<std::uint64_t>(std::llround(radius[i] * radius[i] * radius[i] * quantum));
      ++local[c];
      local[cells + c] += v;
      local[(2 + type[i]) * cells + c] += v;
    }
  }
  out.count.assign(cells, 0);
  out.volume.assign(cells, 0);
  out.component_volume.assign(components * cells, 0);
  out.volume_of.assign(components, 0);
  for (const std::vector<std::uint64_t>& local : partial)
    for (std::size_t c = 0; c < cells; ++c) {
      out.count[c] += static_cast<std::uint32_t>(local[c]);
      out.volume[c] += local[cells + c];
      for (std::size_t k = 0; k < components; ++k) out.component_volume[k * cells + c] += local[(2 + k) * cells + c];
    }
  for (std::size_t c = 0; c < cells; ++c) {
    out.volume_all += out.volume[c];
    for (std::size_t k = 0; k < components; ++k) out.volume_of[k] += out.component_volume[k * cells + c];
  }
  return out;
}

CellIndices component_indices(const ComponentCells& cells, std::size_t k, const CellSampling& s) {
  CellIndices r;
  r.lacey = r.lacey_std_error = r.kramer = r.ashton_valentin = r.rsd = NAN;
  r.cells_total = cells.cells_total;
  if (k >= cells.components || cells.volume_all == 0 || cells.volume_of[k] == 0 ||
      cells.volume_of[k] == cells.volume_all)
    return r;  // nothing to mix
  // The kept cells' least solids volume, in the quanta of r³: V = (4π/3)·r³.
  const double keep = s.keep_fraction * s.packing * s.side * s.side * s.side * cells.quantum * 3 / (4 * kPi);
  r.y = static_cast<double>(cells.volume_of[k]) / static_cast<double>(cells.volume_all);
  double sum_sq = 0, beads = 0;
  for (std::size_t c = 0; c < r.cells_total; ++c) {
    if (cells.count[c] == 0 || static_cast<double>(cells.volume[c]) < keep) continue;
    const double yi = static_cast<double>(cells.component_volume[k * r.cells_total + c]) /
                      static_cast<double>(cells.volume[c]);
    sum_sq += (yi - r.y) * (yi - r.y);
    beads += cells.count[c];
    ++r.cells_kept;
  }
  finish_indices(r, sum_sq, beads);
  return r;
}

std::vector<double> vertical_segregations(const std::vector<double>& height, const std::vector<std::uint16_t>& type,
                                          std::size_t components) {
  const std::size_t n = height.size();
  if (type.size() != n) throw std::invalid_argument("vertical_segregation: one type a bead");
  double sum_all = 0;
  std::vector<double> sum_c(components, 0);
  std::vector<std::size_t> n_c(components, 0);
  for (std::size_t i = 0; i < n; ++i) {
    sum_all += height[i];
    if (type[i] < components) sum_c[type[i]] += height[i], ++n_c[type[i]];
  }
  std::vector<double> sorted(height);
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> out(components, NAN);
  for (std::size_t c = 0; c < components; ++c) {
    if (n_c[c] == 0 || n_c[c] == n) continue;
    const double mean_all = sum_all / n, mean_c = sum_c[c] / n_c[c];
    // The mean height of the n_c highest (or lowest) beads: c's most segregated place.
    double extreme = 0;
    if (mean_c >= mean_all)
      for (std::size_t i = n - n_c[c]; i < n; ++i) extreme += sorted[i];
    else
      for (std::size_t i = 0; i < n_c[c]; ++i) extreme += sorted[i];
    extreme /= n_c[c];
    const double span = std::abs(extreme - mean_all);
    out[c] = span > 0 ? (mean_c - mean_all) / span : 0;
  }
  return out;
}

double vertical_segregation(const std::vector<double>& height, const std::vector<std::uint16_t>& type,
                            std::size_t c) {
  return vertical_segregations(height, type, c + 1)[c];
}

}  // namespace blendem
