#include "blendem/neighbor/verlet_list.hpp"

#include <algorithm>
#include <stdexcept>

namespace blendem {

namespace {

template <class T>
std::size_t capacity_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

// Sizes `v` to `count`, growing it by an eighth when short rather than doubling
// as resize would: the arrays are reused from rebuild to rebuild and change
// little between builds. Their old contents are not kept.
template <class T>
void size_for_reuse(std::vector<T>& v, std::size_t count) {
  if (count > v.capacity()) {
    v.clear();
    v.reserve(count + count / 8);
  }
  v.resize(count);
}

// Calls visit(j) for every candidate j near particle i, in a fixed order: the
// 3 × 3 × 3 cells around its own, x fastest. The three cells of an x row are
// consecutive, and so are their particles: one run each, nine in all.
template <class Visit>
void for_each_candidate(const CellGrid& grid, Vec3 r, Visit&& visit) {
  int cx, cy, cz;
  grid.cell_coords(r, cx, cy, cz);
  const int x0 = std::max(0, cx - 1), x1 = std::min(grid.nx - 1, cx + 1);
  for (int z = std::max(0, cz - 1); z <= std::min(grid.nz - 1, cz + 1); ++z)
    for (int y = std::max(0, cy - 1); y <= std::min(grid.ny - 1, cy + 1); ++y) {
      const std::size_t row = (static_cast<std::size_t>(z) * grid.ny + y) * grid.nx;
      const std::uint32_t end = grid.cell_start[row + x1 + 1];
      for (std::uint32_t k = grid.cell_start[row + x0]; k < end; ++k) visit(grid.particles[k]);
    }
}

// A row is gathered here before it is copied into the list, so that every
// candidate is written and the accepted ones kept by advancing the count: no
// branch on the distance test, and no write beyond the row's end in the list,
// whose next row another thread may be writing.
constexpr std::uint32_t kRowBuffer = 512;

}  // namespace

std::size_t NeighborList::bytes() const {
  return capacity_bytes(offsets) + capacity_bytes(neighbors) + capacity_bytes(tangential) + capacity_bytes(built_at);
}

std::size_t SpringCarry::bytes() const {
  return capacity_bytes(offsets) + capacity_bytes(partner) + capacity_bytes(spring);
}

void collect_springs(const NeighborList& list, SpringCarry& carry) {
  if (list.offsets.empty()) {
    carry.offsets.clear();
    return;
  }
  const std::size_t n = list.offsets.size() - 1;
  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
  carry.offsets.assign(n + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    std::uint32_t live = 0;
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) live += norm2(list.tangential[k]) != 0;
    carry.offsets[i + 1] = live;
  }
  for (std::size_t i = 0; i < n; ++i) carry.offsets[i + 1] += carry.offsets[i];
  size_for_reuse(carry.partner, carry.offsets[n]);
  size_for_reuse(carry.spring, carry.offsets[n]);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    std::uint32_t c = carry.offsets[i];
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
      if (norm2(list.tangential[k]) != 0) {
        carry.partner[c] = list.neighbors[k];
        carry.spring[c] = list.tangential[k];
        ++c;
      }
  }
}

void build_neighbor_list(const CellGrid& grid, std::span<const Vec3> positions, std::span<const double> radius,
                         double skin, std::span<const std::uint32_t> old_index, const SpringCarry& carry,
                         NeighborList& list) {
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
  size_for_reuse(list.neighbors, entries);
  size_for_reuse(list.tangential, entries);

  const bool has_history = carry.offsets.size() == n + 1;
  auto old_of = [&](std::uint32_t j) { return old_index.empty() ? j : old_index[j]; };
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    const std::uint32_t begin = list.offsets[i], end = list.offsets[i + 1];
    if (end - begin < kRowBuffer) {
      std::uint32_t row[kRowBuffer];
      std::uint32_t k = 0;
      for_each_candidate(grid, positions[i], [&](std::uint32_t j) {
        row[k] = j;
        k += is_neighbor(i, j);
        k = std::min(k, kRowBuffer - 1);  // never reached: the count pass bounds k by end - begin
      });
      std::copy(row, row + (end - begin), list.neighbors.begin() + begin);
    } else {
      std::uint32_t k = begin;
      for_each_candidate(grid, positions[i], [&](std::uint32_t j) {
        if (is_neighbor(i, j)) list.neighbors[k++] = j;
      });
    }
    std::fill(list.tangential.begin() + begin, list.tangential.begin() + end, Vec3{});
    if (!has_history) continue;
    // Each live spring goes to the entry of the same partner (a pair listed
    // then and out of reach now loses its spring, as it would have opened).
    const std::uint32_t old_i = old_of(static_cast<std::uint32_t>(i));
    for (std::uint32_t p = carry.offsets[old_i]; p < carry.offsets[old_i + 1]; ++p)
      for (std::uint32_t q = begin; q < end; ++q)
        if (old_of(list.neighbors[q]) == carry.partner[p]) {
          list.tangential[q] = carry.spring[p];
          break;
        }
  }
  list.built_at.assign(positions.begin(), positions.end());
}

}  // namespace blendem
