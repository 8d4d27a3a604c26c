#pragma once
// The neighbor room's own tools for laying rows into slices (not for use
// outside neighbor/): verlet_list.cpp lays the rows of a search with them,
// list_layout.cpp those of a checkpoint (set_rows).
#include <cstddef>
#include <vector>

#include "blendem/neighbor/verlet_list.hpp"

namespace blendem {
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

// Deals each window's rows to its lanes, longest first, of equal lengths
// those with the most touching pairs first (ties in index order), sizes the
// slices (each as wide as its longest row) and the slot arrays for them; the
// slots' contents are left to the caller.
void lay_out_slices(NeighborList& list);

// Marks a lane's slots from its row's length to its slice's width as padding
// (the row itself as partner; a lane with no row pads with its slice's first
// row, which every slice has). The springs are zeroed apart, in one pass.
inline void pad_lane(NeighborList& list, std::size_t lane) {
  const std::size_t s = lane / kSliceRows;
  const std::uint32_t width = (list.slice_start[s + 1] - list.slice_start[s]) / kSliceRows;
  const std::uint32_t row = list.lane_row[lane];
  const std::uint32_t self = row != kNoRow ? row : list.lane_row[s * kSliceRows];
  const std::uint32_t length = row != kNoRow ? list.row_length[row] : 0;
  const std::size_t first = list.slice_start[s] + lane % kSliceRows;
  for (std::uint32_t k = length; k < width; ++k) list.neighbors[first + k * kSliceRows] = self;
}

// Zeroes every spring of the list.
void zero_springs(NeighborList& list);

// The lanes past the last particle, all padding.
void pad_tail(NeighborList& list);

// Each slice's touch width: the most touching pairs of its rows (a count
// of 255 stands for that many or more, when the slice is wider).
void measure_touch_width(NeighborList& list);

// Each slice's live width: one past its last column that holds a non-zero
// spring, at least its touch width (0 without one).
void measure_live_width(NeighborList& list);

// The spring of a pair's other entry: the two sides compute the same
// expressions with the normal reversed, so each non-zero component is exactly
// negated, while a zero comes out of the same operation on both sides with
// the same sign (x − x is +0 whatever the sign of x).
inline Vec3 mirrored(Vec3 s) {
  auto flip = [](double x) { return x == 0 ? x : -x; };
  return {flip(s.x), flip(s.y), flip(s.z)};
}

}  // namespace blendem
