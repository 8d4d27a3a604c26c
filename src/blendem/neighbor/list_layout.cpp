#include "blendem/neighbor/list_layout.hpp"

#include <algorithm>
#include <atomic>

#include "blendem/neighbor/pair_phase_plan.hpp"

namespace blendem {
namespace {

// order[0 .. count) = first + the indices of `length` from the longest to the
// shortest, equal lengths in index order: a counting sort (rows are short), the
// library's stable sort when some row is not.
void deal_longest_first(const std::uint32_t* length, std::uint32_t count, std::uint32_t first,
                        std::uint32_t* order) {
  constexpr std::uint32_t kBuckets = 128;
  std::uint32_t longest = 0;
  for (std::uint32_t q = 0; q < count; ++q) longest = std::max(longest, length[q]);
  if (longest >= kBuckets) {
    for (std::uint32_t q = 0; q < count; ++q) order[q] = first + q;
    std::stable_sort(order, order + count,
                     [&](std::uint32_t a, std::uint32_t b) { return length[a - first] > length[b - first]; });
    return;
  }
  std::uint32_t start[kBuckets + 1] = {};  // start[L]: rows longer than L
  for (std::uint32_t q = 0; q < count; ++q) ++start[length[q]];
  std::uint32_t longer = 0;
  for (std::uint32_t l = longest + 1; l-- > 0;) {
    const std::uint32_t here = start[l];
    start[l] = longer;
    longer += here;
  }
  for (std::uint32_t q = 0; q < count; ++q) order[start[length[q]]++] = first + q;
}

}  // namespace

// Deals each window's rows to its lanes, longest first, of equal lengths
// those with the most touching pairs first (ties in index order), sizes the
// slices (each as wide as its longest row) and the slot arrays for them; the
// slots' contents are left to the caller.
void lay_out_slices(NeighborList& list) {
  const std::size_t n = list.row_length.size();
  const std::size_t slices = (n + kSliceRows - 1) / kSliceRows;  // windows are whole slices but the last
  const std::size_t windows = (n + kLaneWindow - 1) / kLaneWindow;
  const std::ptrdiff_t sw = static_cast<std::ptrdiff_t>(windows);
  list.row_lane.resize(n);
  list.lane_row.assign(slices * kSliceRows, kNoRow);
  list.slice_start.assign(slices + 1, 0);
  // Of equal lengths, the most touching pairs first: then the touching
  // columns of a slice end nearer together, and more of the columns past
  // them are skipped (touch_width): 0.98 slots a bead of 4.35 on the 100 000
  // bed, against 0.31 with ties in index order. Touching first, then longest,
  // skipped more (2.39 of 5.28) but padded the list past the memory target.
  const bool dealt_by_touching = list.row_touching.size() == n;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t w = 0; w < sw; ++w) {
    const std::uint32_t first = static_cast<std::uint32_t>(w * kLaneWindow);
    const std::uint32_t count = static_cast<std::uint32_t>(std::min<std::size_t>(kLaneWindow, n - first));
    std::uint32_t order[kLaneWindow];
    if (dealt_by_touching) {
      std::uint32_t by_touching[kLaneWindow], length[kLaneWindow], rank[kLaneWindow];
      for (std::uint32_t q = 0; q < count; ++q) length[q] = list.row_touching[first + q];
      deal_longest_first(length, count, first, by_touching);
      for (std::uint32_t q = 0; q < count; ++q) length[q] = list.row_length[by_touching[q]];
      deal_longest_first(length, count, 0, rank);  // stable: of equal lengths, the most touching first
      for (std::uint32_t q = 0; q < count; ++q) order[q] = by_touching[rank[q]];
    } else {
      deal_longest_first(list.row_length.data() + first, count, first, order);
    }
    for (std::uint32_t q = 0; q < count; ++q) {
      list.row_lane[order[q]] = first + q;
      list.lane_row[first + q] = order[q];
    }
  }
  std::uint64_t slots = 0, entries = 0;
  for (std::size_t s = 0; s < slices; ++s) {
    std::uint32_t width = 0;
    for (std::size_t lane = s * kSliceRows; lane < (s + 1) * kSliceRows; ++lane)
      if (list.lane_row[lane] != kNoRow) {
        width = std::max(width, list.row_length[list.lane_row[lane]]);
        entries += list.row_length[list.lane_row[lane]];
      }
    slots += static_cast<std::uint64_t>(width) * kSliceRows;
    if (slots > 0x7FFFFFF0u) throw std::runtime_error("neighbor list too large");
    list.slice_start[s + 1] = static_cast<std::uint32_t>(slots);
  }
  list.entries = entries;
  size_for_reuse(list.neighbors, slots);
  size_for_reuse(list.springs, std::size_t{list.history_width} * slots);
}


void zero_springs(NeighborList& list) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(list.springs.size());
  double* springs = list.springs.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < n; ++k) springs[k] = 0;
}

// The lanes past the last particle, all padding.
void pad_tail(NeighborList& list) {
  for (std::size_t lane = list.row_length.size(); lane < list.lane_row.size(); ++lane) pad_lane(list, lane);
}

// Each slice's touch width: the most touching pairs of its rows (a count
// of 255 stands for that many or more, when the slice is wider).
void measure_touch_width(NeighborList& list) {
  const std::size_t slices = list.slice_count();
  list.touch_width.resize(slices);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(slices); ++s) {
    const std::uint32_t width = (list.slice_start[s + 1] - list.slice_start[s]) / kSliceRows;
    std::uint32_t most = 0;
    const std::size_t first = static_cast<std::size_t>(s) * kSliceRows;
    for (std::size_t lane = first; lane < first + kSliceRows; ++lane)
      if (list.lane_row[lane] != kNoRow) {
        const std::uint32_t t = list.row_touching[list.lane_row[lane]];
        most = std::max(most, t == 255 ? width : t);
      }
    list.touch_width[s] = most;
  }
}

// Each slice's live width: one past its last column that holds a non-zero
// spring, at least its touch width (0 without one).
void measure_live_width(NeighborList& list) {
  const std::size_t slices = list.slice_count();
  const bool touch = list.touch_width.size() == slices;
  list.live_width.resize(slices);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(slices); ++s) {
    const std::uint32_t first = list.slice_start[s];
    const std::uint32_t width = (list.slice_start[s + 1] - first) / kSliceRows;
    const std::uint32_t floor = touch ? std::min(list.touch_width[s], width) : 0;
    const std::size_t w = list.history_width;
    const double* spring = list.springs.data() + w * first;
    auto holds_spring = [&](std::uint32_t k) {
      const double* column = spring + w * kSliceRows * k;
      return std::any_of(column, column + w * kSliceRows, [](double x) { return x != 0; });
    };
    std::uint32_t live = width;
    while (live > floor && !holds_spring(live - 1)) --live;
    list.live_width[s] = live;
  }
}

std::vector<std::uint8_t> touching_at_build(std::span<const std::uint32_t> offsets,
                                            std::span<const std::uint32_t> partner, std::span<const Vec3> built_at,
                                            std::span<const double> radius) {
  const std::size_t n = offsets.empty() ? 0 : offsets.size() - 1;
  if (built_at.size() < n || radius.size() < n) return {};  // no build to go by: dealt by length
  std::vector<std::uint8_t> touching(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::uint32_t j = partner[k];
      // mark_neighbors' test, operation for operation.
      const double dx = built_at[i].x - built_at[j].x, dy = built_at[i].y - built_at[j].y,
                   dz = built_at[i].z - built_at[j].z;
      const double contact = radius[i] + radius[j];
      count += dx * dx + dy * dy + dz * dz < contact * contact;
    }
    touching[i] = static_cast<std::uint8_t>(std::min<std::uint32_t>(count, 255));
  }
  return touching;
}

void set_rows(std::span<const std::uint32_t> offsets, std::span<const std::uint32_t> partner,
              std::span<const Vec3> spring, NeighborList& list, std::span<const std::uint8_t> touching,
              std::span<const Vec3> rolling) {
  const unsigned w = list.history_width;
  const bool with_rolling = w == kRollingHistory && !rolling.empty();
  const std::size_t n = offsets.empty() ? 0 : offsets.size() - 1;
  list.row_length.resize(n);
  // Without one count a row, the lanes are dealt by length alone and the
  // kernel takes every column.
  list.row_touching.assign(touching.begin(), touching.end());
  if (list.row_touching.size() != n) list.row_touching.clear();
  for (std::size_t i = 0; i < n; ++i) list.row_length[i] = offsets[i + 1] - offsets[i];
  lay_out_slices(list);
  zero_springs(list);
  for (std::size_t i = 0; i < n; ++i) {
    pad_lane(list, list.row_lane[i]);
    for (std::uint32_t k = 0; k < list.row_length[i]; ++k) {
      list.neighbors[list.slot(i, k)] = partner[offsets[i] + k];
      set_spring(list.springs.data(), list.slot(i, k), spring[offsets[i] + k], w);
      if (with_rolling) set_spring(list.springs.data(), list.slot(i, k), rolling[offsets[i] + k], w, 3);
    }
  }
  pad_tail(list);
  if (list.row_touching.empty())
    list.touch_width.clear();
  else
    measure_touch_width(list);
  measure_live_width(list);
  plan_phases(list);
}

// Slice by slice, column by column, so that the slots are read in the order
// they are stored; each lane's row comes out in its own order (k ascending),
// as a row-by-row reading would give it.
void collect_springs(const NeighborList& list, SpringCarry& carry) {
  if (list.slice_start.empty()) {
    carry.offsets.clear();
    return;
  }
  const std::size_t n = list.row_count();
  const std::ptrdiff_t slices = static_cast<std::ptrdiff_t>(list.slice_count());
  // Whether slot e of row `row` holds a live spring that the row's side keeps
  // (padding lists the row itself, so it never does).
  auto live = [&](std::size_t e, std::uint32_t row) {
    return list.neighbors[e] > row && list.holds_history(e);
  };
  carry.offsets.assign(n + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < slices; ++s) {
    const std::size_t base = list.slice_start[s];
    const std::uint32_t width = (list.slice_start[s + 1] - list.slice_start[s]) / kSliceRows;
    std::uint32_t count[kSliceRows] = {};
    for (std::uint32_t k = 0; k < width; ++k)
      for (std::uint32_t l = 0; l < kSliceRows; ++l) {
        const std::uint32_t row = list.lane_row[s * kSliceRows + l];
        count[l] += row != kNoRow && live(base + k * kSliceRows + l, row);
      }
    for (std::uint32_t l = 0; l < kSliceRows; ++l)
      if (list.lane_row[s * kSliceRows + l] != kNoRow) carry.offsets[list.lane_row[s * kSliceRows + l] + 1] = count[l];
  }
  for (std::size_t i = 0; i < n; ++i) carry.offsets[i + 1] += carry.offsets[i];
  size_for_reuse(carry.partner, carry.offsets[n]);
  size_for_reuse(carry.spring, carry.offsets[n]);
  const bool with_rolling = list.history_width == kRollingHistory;
  if (with_rolling)
    size_for_reuse(carry.rolling, carry.offsets[n]);
  else
    carry.rolling.clear();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < slices; ++s) {
    const std::size_t base = list.slice_start[s];
    const std::uint32_t width = (list.slice_start[s + 1] - list.slice_start[s]) / kSliceRows;
    std::uint32_t next[kSliceRows];
    for (std::uint32_t l = 0; l < kSliceRows; ++l) {
      const std::uint32_t row = list.lane_row[s * kSliceRows + l];
      next[l] = row != kNoRow ? carry.offsets[row] : 0;
    }
    for (std::uint32_t k = 0; k < width; ++k)
      for (std::uint32_t l = 0; l < kSliceRows; ++l) {
        const std::uint32_t row = list.lane_row[s * kSliceRows + l];
        const std::size_t e = base + k * kSliceRows + l;
        if (row == kNoRow || !live(e, row)) continue;
        carry.partner[next[l]] = list.neighbors[e];
        carry.spring[next[l]] = list.spring(e);
        if (with_rolling) carry.rolling[next[l]] = list.rolling_spring(e);
        ++next[l];
      }
  }
}

}  // namespace blendem
