#pragma once
// Full Verlet neighbor list with a skin, in compressed rows: particle i's
// partners are neighbors[offsets[i] .. offsets[i+1]). Each pair appears in both
// rows, so every particle sums its own contacts in a fixed order: the forces
// are the same on any thread count, and no two threads write one particle.
//
// Each entry carries the tangential spring of its contact. The two entries of
// a pair hold exact negatives of each other, because both sides evaluate the
// same expressions with the normal reversed.
#include <cstdint>
#include <span>
#include <vector>

#include "blendem/core/vec3.hpp"
#include "blendem/neighbor/cell_grid.hpp"

namespace blendem {

struct NeighborList {
  std::vector<std::uint32_t> offsets;     // N + 1
  std::vector<std::uint32_t> neighbors;   // partner's array index
  std::vector<Vec3> tangential;           // m, tangential spring; zero when not in contact
  std::vector<Vec3> built_at;             // positions when the list was built
  double skin = 0;                        // m

  std::size_t entry_count() const { return neighbors.size(); }
  std::size_t bytes() const;
};

// The live springs of a list (those not zero), row by row, taken out before the
// list is rebuilt in place: only they need carrying over, and they are about
// half its entries. Kept from rebuild to rebuild so that its arrays are reused.
struct SpringCarry {
  std::vector<std::uint32_t> offsets;  // N + 1 of the list they came from; empty when there is none
  std::vector<std::uint32_t> partner;  // the partner's array index in that list
  std::vector<Vec3> spring;            // m
  std::size_t bytes() const;
};

// Copies the live springs of `list` into `carry`.
void collect_springs(const NeighborList& list, SpringCarry& carry);

// Builds `list` for `positions` (radius per particle; a pair is listed when the
// gap is below `skin`), reusing its arrays. The springs of `carry` are carried
// to the new entries of the same pairs; `old_index[i]` is the index that
// particle i had when they were collected (identity when empty: the particles
// were not re-sorted in between).
void build_neighbor_list(const CellGrid& grid, std::span<const Vec3> positions, std::span<const double> radius,
                         double skin, std::span<const std::uint32_t> old_index, const SpringCarry& carry,
                         NeighborList& list);

}  // namespace blendem
