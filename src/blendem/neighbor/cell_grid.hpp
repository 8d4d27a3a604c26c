#pragma once
// A uniform grid of cubic cells over the domain, filled by a stable counting
// sort. The particles are re-sorted for memory locality cell by cell, the
// cells taken along a Morton (Z-order) curve.
#include <cstdint>
#include <span>
#include <vector>

#include "blendem/core/vec3.hpp"

namespace blendem {

struct CellGrid {
  Vec3 origin;           // m, corner of cell (0,0,0)
  double cell_size = 0;  // m, at least the neighbor cutoff
  int nx = 0, ny = 0, nz = 0;
  std::vector<std::uint32_t> cell_start;  // ncells + 1 offsets into `particles`
  std::vector<std::uint32_t> particles;   // particle indices, cell by cell
  std::vector<std::uint32_t> cell_of;     // cell of each particle

  // Sizes the grid over [lo, hi] with cells no smaller than `min_cell` (m).
  void configure(Vec3 lo, Vec3 hi, double min_cell);
  std::size_t cell_count() const { return static_cast<std::size_t>(nx) * ny * nz; }
  // Cell coordinates and index of a position; positions outside the domain
  // (and NaN) fall in edge cells.
  void cell_coords(Vec3 r, int& cx, int& cy, int& cz) const;
  std::uint32_t cell_index(Vec3 r) const;
  void assign(std::span<const Vec3> positions);
  // The particles (after assign) cell by cell, the cells in Morton order:
  // neighbors in space end up near in memory along all three axes, not only
  // along x (a plane of cells apart along z in the cells' own order).
  std::vector<std::uint32_t> morton_order() const;
  std::size_t bytes() const;
};

}  // namespace blendem
