#include "blendem/neighbor/verlet_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace blendem {

std::size_t NeighborList::bytes() const {
  return offsets.capacity() * 4 + neighbors.capacity() * 4 + partner_id.capacity() * 4 +
         tangential.capacity() * sizeof(Vec3) + built_at.capacity() * sizeof(Vec3);
}

namespace {

// Calls visit(j) for every candidate j near particle i, in a fixed order.
template <class Visit>
void for_each_candidate(const CellGrid& grid, Vec3 r, Visit&& visit) {
  int cx, cy, cz;
  grid.cell_coords(r, cx, cy, cz);
  for (int z = std::max(0, cz - 1); z <= std::min(grid.nz - 1, cz + 1); ++z)
    for (int y = std::max(0, cy - 1); y <= std::min(grid.ny - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(grid.nx - 1, cx + 1); ++x) {
        const std::size_t c = (static_cast<std::size_t>(z) * grid.ny + y) * grid.nx + x;
        for (std::uint32_t k = grid.cell_start[c]; k < grid.cell_start[c + 1]; ++k) visit(grid.particles[k]);
      }
}

}  // namespace

void build_neighbor_list(const CellGrid& grid, std::span<const Vec3> positions, std::span<const double> radius,
                         std::span<const std::uint32_t> ids, double skin, std::span<const std::uint32_t> old_index,
                         const NeighborList& previous, NeighborList& list) {
  const std::size_t n = positions.size();
  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
  list.skin = skin;
  list.offsets.assign(n + 1, 0);

  auto is_neighbor = [&](std::size_t i, std::size_t j) {
    if (i == j) return false;
    const double reach = radius[i] + radius[j] + skin;
    return norm2(positions[i] - positions[j]) < reach * reach;
  };

#pragma omp parallel for schedule(dynamic, 1024)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    std::uint32_t count = 0;
    for_each_candidate(grid, positions[i], [&](std::uint32_t j) { count += is_neighbor(i, j); });
    list.offsets[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) list.offsets[i + 1] += list.offsets[i];
  if (list.offsets[n] > 0xFFFFFFF0u) throw std::runtime_error("neighbor list too large");
  const std::size_t entries = list.offsets[n];
  // Grown by an eighth when short, not doubled as resize would: the arrays are
  // reused from rebuild to rebuild (rebuild_policy.hpp) and the list changes
  // little between builds.
  if (entries > list.tangential.capacity()) {
    const std::size_t room = entries + entries / 8;
    list.neighbors.reserve(room);
    list.partner_id.reserve(room);
    list.tangential.reserve(room);
  }
  list.neighbors.resize(entries);
  list.partner_id.resize(entries);
  list.tangential.resize(entries);

  const bool has_history = previous.offsets.size() == n + 1 && !previous.partner_id.empty();
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    std::uint32_t k = list.offsets[i];
    for_each_candidate(grid, positions[i], [&](std::uint32_t j) {
      if (!is_neighbor(i, j)) return;
      list.neighbors[k] = j;
      list.partner_id[k] = ids[j];
      list.tangential[k] = Vec3{};
      ++k;
    });
    if (!has_history) continue;
    // Carry each live spring over by the partner's stable id.
    const std::uint32_t old_i = old_index.empty() ? static_cast<std::uint32_t>(i) : old_index[i];
    for (std::uint32_t p = previous.offsets[old_i]; p < previous.offsets[old_i + 1]; ++p) {
      const Vec3 spring = previous.tangential[p];
      if (norm2(spring) == 0) continue;
      for (std::uint32_t q = list.offsets[i]; q < list.offsets[i + 1]; ++q)
        if (list.partner_id[q] == previous.partner_id[p]) {
          list.tangential[q] = spring;
          break;
        }
    }
  }
  list.built_at.assign(positions.begin(), positions.end());
}

double max_displacement_since_build(const NeighborList& list, std::span<const Vec3> positions) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(positions.size());
  if (list.built_at.size() != positions.size()) return INFINITY;
  double worst2 = 0;
#pragma omp parallel for reduction(max : worst2) schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) worst2 = std::max(worst2, norm2(positions[i] - list.built_at[i]));
  return std::sqrt(worst2);
}

}  // namespace blendem
