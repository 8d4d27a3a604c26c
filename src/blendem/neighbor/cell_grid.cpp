#include "blendem/neighbor/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace blendem {

void CellGrid::configure(Vec3 lo, Vec3 hi, double min_cell) {
  const Vec3 extent = hi - lo;
  // Cap the cell count so that a huge, sparse domain cannot exhaust memory.
  constexpr double kMaxCells = 64.0 * 1024 * 1024;
  double size = min_cell;
  while ((std::floor(extent.x / size) + 1) * (std::floor(extent.y / size) + 1) * (std::floor(extent.z / size) + 1) >
         kMaxCells)
    size *= 1.25;
  cell_size = size;
  origin = lo;
  nx = std::max(1, static_cast<int>(std::floor(extent.x / size)));
  ny = std::max(1, static_cast<int>(std::floor(extent.y / size)));
  nz = std::max(1, static_cast<int>(std::floor(extent.z / size)));
  // Cells are at least `size` wide; stretch them to cover the domain exactly.
  cell_size = std::max({extent.x / nx, extent.y / ny, extent.z / nz, size});
  cell_start.assign(cell_count() + 1, 0);
}

void CellGrid::cell_coords(Vec3 r, int& cx, int& cy, int& cz) const {
  const double inv = 1.0 / cell_size;
  auto clamp_cell = [](double v, int n) {
    if (!(v >= 0)) return 0;  // also NaN
    const int c = static_cast<int>(v);
    return c >= n ? n - 1 : c;
  };
  cx = clamp_cell((r.x - origin.x) * inv, nx);
  cy = clamp_cell((r.y - origin.y) * inv, ny);
  cz = clamp_cell((r.z - origin.z) * inv, nz);
}

std::uint32_t CellGrid::cell_index(Vec3 r) const {
  int cx, cy, cz;
  cell_coords(r, cx, cy, cz);
  return static_cast<std::uint32_t>((cz * ny + cy) * nx + cx);
}

void CellGrid::assign(std::span<const Vec3> positions) {
  const std::size_t n = positions.size();
  cell_of.resize(n);
  particles.resize(n);
  std::fill(cell_start.begin(), cell_start.end(), 0u);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) cell_of[i] = cell_index(positions[i]);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i] + 1];
  for (std::size_t c = 0; c < cell_count(); ++c) cell_start[c + 1] += cell_start[c];
  // Stable fill: within a cell, particles keep their index order.
  std::vector<std::uint32_t> cursor(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) particles[cursor[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

namespace {
// The bits of v (21 of them) spread to every third bit.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1FFFFF;
  v = (v | v << 32) & 0x1F00000000FFFFull;
  v = (v | v << 16) & 0x1F0000FF0000FFull;
  v = (v | v << 8) & 0x100F00F00F00F00Full;
  v = (v | v << 4) & 0x10C30C30C30C30C3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}
}  // namespace

std::vector<std::uint32_t> CellGrid::morton_order() const {
  // Only the cells that hold particles need a place on the curve (a mixer's
  // grid has ten times more cells than beads), and their keys are sorted by
  // value, not through an index into a key array: the re-sort of a 400 000-bead
  // mixer took 340 ms with all its 3.5 million cells sorted indirectly.
  struct Keyed {
    std::uint64_t key;
    std::uint32_t cell;
  };
  std::vector<Keyed> filled;
  filled.reserve(particles.size());
  const std::size_t cells = cell_count();
  for (std::size_t c = 0; c < cells; ++c) {
    if (cell_start[c + 1] == cell_start[c]) continue;
    const std::uint64_t x = c % nx, y = c / nx % ny, z = c / (static_cast<std::size_t>(nx) * ny);
    // Distinct cells have distinct keys (at most 2²¹ cells a side, configure's
    // cap keeps far below): the order is fixed.
    filled.push_back({spread_bits(x) | spread_bits(y) << 1 | spread_bits(z) << 2, static_cast<std::uint32_t>(c)});
  }
  std::sort(filled.begin(), filled.end(), [](const Keyed& a, const Keyed& b) { return a.key < b.key; });
  std::vector<std::uint32_t> out;
  out.reserve(particles.size());
  for (const Keyed& f : filled)
    out.insert(out.end(), particles.begin() + cell_start[f.cell], particles.begin() + cell_start[f.cell + 1]);
  return out;
}

std::size_t CellGrid::bytes() const {
  return (cell_start.capacity() + particles.capacity() + cell_of.capacity()) * sizeof(std::uint32_t);
}

}  // namespace blendem
