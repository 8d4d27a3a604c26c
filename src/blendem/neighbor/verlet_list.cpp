#include "blendem/neighbor/verlet_list.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "blendem/core/reduce.hpp"
#include "blendem/neighbor/list_layout.hpp"
#include "blendem/neighbor/pair_phase_plan.hpp"

namespace blendem {

namespace {

// In NeighborList::found, the flag of a partner that touches the row's particle.
constexpr std::uint32_t kTouchBit = 0x80000000u;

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

// The candidates of one cell's particles: the particles of the 3 × 3 × 3
// cells around it in for_each_candidate's order, copied out once for all of
// the cell's particles, so that each one's distance tests run over contiguous
// arrays (SIMD) and the rows come out as for_each_candidate lists them.
// Fixed arrays rather than vectors grown to fit: with vectors (no fallback
// path) the mixer's neighbor phase measured 5-7% slower.
struct CellCandidates {
  static constexpr std::uint32_t kMax = 1024;
  std::uint32_t count = 0;
  alignas(64) std::uint32_t index[kMax];
  alignas(64) double x[kMax], y[kMax], z[kMax], r[kMax];
};

// Fills `c` for cell `cell`; false when the candidates do not fit (the caller
// then visits them particle by particle). A candidate at or below the cell's
// lowest index is in none of its particles' rows (each pair is listed from its
// lower index), so it is not copied: about half of them, in the array order
// of the Morton curve. The rows are the same.
bool gather_candidates(const CellGrid& grid, std::size_t cell, std::span<const Vec3> positions,
                       std::span<const double> radius, CellCandidates& c) {
  const int cx = static_cast<int>(cell % grid.nx), cy = static_cast<int>(cell / grid.nx % grid.ny),
            cz = static_cast<int>(cell / (static_cast<std::size_t>(grid.nx) * grid.ny));
  const int x0 = std::max(0, cx - 1), x1 = std::min(grid.nx - 1, cx + 1);
  std::uint32_t lowest = kNoRow;
  for (std::uint32_t k = grid.cell_start[cell]; k < grid.cell_start[cell + 1]; ++k)
    lowest = std::min(lowest, grid.particles[k]);
  c.count = 0;
  for (int z = std::max(0, cz - 1); z <= std::min(grid.nz - 1, cz + 1); ++z)
    for (int y = std::max(0, cy - 1); y <= std::min(grid.ny - 1, cy + 1); ++y) {
      const std::size_t row = (static_cast<std::size_t>(z) * grid.ny + y) * grid.nx;
      const std::uint32_t begin = grid.cell_start[row + x0], end = grid.cell_start[row + x1 + 1];
      if (c.count + (end - begin) > CellCandidates::kMax) return false;
      for (std::uint32_t k = begin; k < end; ++k) {
        const std::uint32_t j = grid.particles[k];
        if (j <= lowest) continue;
        c.index[c.count] = j;
        c.x[c.count] = positions[j].x, c.y[c.count] = positions[j].y, c.z[c.count] = positions[j].z;
        c.r[c.count] = radius[j];
        ++c.count;
      }
    }
  return true;
}

// Bit 0 of ok[q]: candidate q is particle i's neighbor above it (each pair is
// listed once, in the lower index's row); bit 1: the two touch, by the pair
// kernel's test.
void mark_neighbors(const CellCandidates& c, std::uint32_t i, Vec3 ri, double Ri, double skin, std::uint8_t* ok) {
#pragma omp simd
  for (std::uint32_t q = 0; q < c.count; ++q) {
    const double dx = ri.x - c.x[q], dy = ri.y - c.y[q], dz = ri.z - c.z[q];
    const double contact = Ri + c.r[q], reach = contact + skin;
    const double dist2 = dx * dx + dy * dy + dz * dz;
    const int listed = (dist2 < reach * reach) & (c.index[q] > i);
    ok[q] = static_cast<std::uint8_t>(listed | (listed & (dist2 < contact * contact)) << 1);
  }
}

// The listed candidates in candidate order: row[k] their indices, touch[k]
// whether they touch; returns how many. Eight flags at a time, visiting only
// the listed ones (about one candidate in ten): the loop over every
// candidate was a sixth of a build.
std::uint32_t compact_row(const CellCandidates& c, const std::uint8_t* ok, std::uint32_t* row, std::uint8_t* touch) {
  std::uint32_t length = 0;
  for (std::uint32_t w = 0; w < c.count; w += 8) {
    std::uint64_t flags;
    std::memcpy(&flags, ok + w, sizeof flags);
    // Bit b: bit 0 of byte b, the listed flag of candidate w + b.
    std::uint64_t listed = ((flags & 0x0101010101010101ull) * 0x0102040810204080ull) >> 56;
    if (c.count - w < 8) listed &= (std::uint64_t{1} << (c.count - w)) - 1;
    for (; listed != 0; listed &= listed - 1) {
      const std::uint32_t q = w + static_cast<std::uint32_t>(std::countr_zero(listed));
      row[length] = c.index[q];
      touch[length] = ok[q] >> 1;
      ++length;
    }
  }
  return length;
}

struct RowScratch {
  CellCandidates cand;
  alignas(64) std::uint8_t ok[CellCandidates::kMax] = {};  // compact_row reads whole words
  alignas(64) std::uint32_t row[CellCandidates::kMax];
  alignas(64) std::uint8_t touch[CellCandidates::kMax];
  std::vector<std::uint32_t> long_row;  // for a cell whose candidates do not fit
  std::vector<std::uint8_t> long_touch;
};

// Calls visit(i, row, touch, length) for every particle i, cell by cell (a
// cell's particles share their candidates), on the calling threads: row[q] is
// its q-th neighbor above it in for_each_candidate's order, touch[q] whether
// the two touch (the pair kernel's test). Each thread then calls finish().
template <class Visit, class Finish>
void for_each_row(const CellGrid& grid, std::span<const Vec3> positions, std::span<const double> radius, double skin,
                  Visit&& visit, Finish&& finish) {
  const std::ptrdiff_t cells = static_cast<std::ptrdiff_t>(grid.cell_count());
#pragma omp parallel
  {
    const auto scratch = std::make_unique<RowScratch>();  // once a thread: 45 kB, too much for its stack
    RowScratch& t = *scratch;
#pragma omp for schedule(dynamic, 512)
    for (std::ptrdiff_t cell = 0; cell < cells; ++cell) {
      const std::uint32_t begin = grid.cell_start[cell], end = grid.cell_start[cell + 1];
      if (begin == end) continue;
      const bool gathered = gather_candidates(grid, static_cast<std::size_t>(cell), positions, radius, t.cand);
      for (std::uint32_t k = begin; k < end; ++k) {
        const std::uint32_t i = grid.particles[k];
        if (gathered) {
          mark_neighbors(t.cand, i, positions[i], radius[i], skin, t.ok);
          visit(i, t.row, t.touch, compact_row(t.cand, t.ok, t.row, t.touch));
          continue;
        }
        t.long_row.clear();
        t.long_touch.clear();
        for_each_candidate(grid, positions[i], [&](std::uint32_t j) {
          const double contact = radius[i] + radius[j], reach = contact + skin;
          const double dist2 = norm2(positions[i] - positions[j]);
          if (j <= i || !(dist2 < reach * reach)) return;
          t.long_row.push_back(j);
          t.long_touch.push_back(dist2 < contact * contact);
        });
        visit(i, t.long_row.data(), t.long_touch.data(), static_cast<std::uint32_t>(t.long_row.size()));
      }
    }
    finish();
  }
}

}  // namespace

std::size_t NeighborList::bytes() const {
  return capacity_bytes(row_length) + capacity_bytes(row_lane) + capacity_bytes(lane_row) +
         capacity_bytes(slice_start) + capacity_bytes(neighbors) + capacity_bytes(springs) +
         capacity_bytes(built_at) + capacity_bytes(phase_start) + capacity_bytes(phase_blocks) +
         capacity_bytes(after_start) + capacity_bytes(after) + capacity_bytes(firsts_start) + capacity_bytes(firsts) +
         capacity_bytes(run_start) +
         capacity_bytes(found) + capacity_bytes(touch_width) + capacity_bytes(live_width) + capacity_bytes(row_touching);
}

std::size_t SpringCarry::bytes() const {
  return capacity_bytes(offsets) + capacity_bytes(partner) + capacity_bytes(spring) + capacity_bytes(rolling);
}

void build_neighbor_list(const CellGrid& grid, std::span<const Vec3> positions, std::span<const double> radius,
                         double skin, std::span<const std::uint32_t> old_index, const SpringCarry& carry,
                         NeighborList& list, bool touching_only, const GhostPairs& ghosts) {
  const std::size_t n = positions.size();
  if (n > kTouchBit) throw std::runtime_error("too many particles for the neighbor list (2³¹ at most)");
  list.skin = skin;
  list.row_length.resize(n);
  list.row_touching.resize(n);

  // One search: the rows go into list.found as they are found (a row's
  // particle and length, then its partners with the touch flag in the top
  // bit), each thread copying its rows there a few thousand words at a time,
  // and are laid into the slices once the lengths are known. A second search
  // instead cost a quarter of the mixer's neighbor phase (docs/bench-log/2026-12-15.md).
  // found is sized by the last build; when it is short, the search is run again
  // into one of the size it needed.
  std::vector<std::uint32_t>& found = list.found;
  std::size_t need = 2 * n + std::max(list.entries, 4 * n);
  std::atomic<std::size_t> used{0};
  // Each thread's buffer on a cache line of its own: side by side, every
  // push_back of one thread took the line of the other's size away (false
  // sharing: a quarter of the mixer's search on two threads,
  // docs/bench-log/2026-12-17.md).
  struct alignas(64) Local {
    std::vector<std::uint32_t> words;
  };
  std::vector<Local> local(static_cast<std::size_t>(omp_get_max_threads()));
  for (int attempt = 0; attempt < 2; ++attempt) {
    size_for_reuse(found, std::max(found.size(), need));
    found.resize(found.capacity());  // all of it: the slack is what a longer list may take
    used = 0;
    auto flush = [&](std::vector<std::uint32_t>& mine) {
      const std::size_t at = used.fetch_add(mine.size(), std::memory_order_relaxed);
      if (at + mine.size() <= found.size()) std::copy(mine.begin(), mine.end(), found.begin() + at);
      mine.clear();
    };
    for_each_row(
        grid, positions, radius, skin,
        [&](std::uint32_t i, const std::uint32_t* row, const std::uint8_t* touch, std::uint32_t found_length) {
          std::vector<std::uint32_t>& mine = local[omp_get_thread_num()].words;
          // A rank's part lists only its own pairs (GhostPairs); one process all.
          const bool all = ghosts.owned >= n;
          auto listed = [&](std::uint32_t q) { return all || ghosts.listed(i, row[q]); };
          std::uint32_t length = found_length;
          if (!all) {
            length = 0;
            for (std::uint32_t q = 0; q < found_length; ++q) length += listed(q);
          }
          mine.push_back(i);
          mine.push_back(length);
          // The touching partners first, so that a slice's last columns hold
          // pairs apart, which the kernel may skip (touch_width).
          std::uint32_t touching = 0;
          for (std::uint32_t q = 0; q < found_length; ++q)
            if (touch[q] && listed(q)) mine.push_back(row[q] | kTouchBit), ++touching;
          for (std::uint32_t q = 0; q < found_length; ++q)
            if (!touch[q] && listed(q)) mine.push_back(row[q]);
          list.row_length[i] = length;
          list.row_touching[i] = static_cast<std::uint8_t>(std::min<std::uint32_t>(touching, 255));
          if (mine.size() >= 4096) flush(mine);
        },
        [&] { flush(local[omp_get_thread_num()].words); });
    if (used <= found.size()) break;
    need = used;
  }
  const std::size_t found_words = used;
  lay_out_slices(list);
  zero_springs(list);

  const bool has_history = carry.offsets.size() == n + 1;
  const unsigned width = list.history_width;
  const bool with_rolling = width == kRollingHistory && carry.rolling.size() == carry.spring.size();
  auto old_of = [&](std::uint32_t j) { return old_index.empty() ? j : old_index[j]; };
  // Row i's entries (its partners `row[0 .. length)`) and their springs; with
  // `touching_only`, only the entries whose `touch` is set take theirs.
  auto fill_row = [&](std::uint32_t i, const std::uint32_t* entry) {
    const std::uint32_t length = list.row_length[i];
    pad_lane(list, list.row_lane[i]);
    std::uint32_t* const slots = list.neighbors.data() + list.slot(i, 0);
    for (std::uint32_t q = 0; q < length; ++q) slots[q * kSliceRows] = entry[q] & ~kTouchBit;
    if (!has_history) return;
    // Each entry takes the live spring of its pair, if there was one (a pair
    // listed then and out of reach now loses it, as it would have opened); the
    // carry holds it from the lower old index's side.
    const std::uint32_t old_i = old_of(i);
    for (std::uint32_t q = 0; q < length; ++q) {
      if (touching_only && !(entry[q] & kTouchBit)) continue;
      const std::uint32_t old_j = old_of(entry[q] & ~kTouchBit);
      const bool own_side = old_i < old_j;
      const std::uint32_t owner = own_side ? old_i : old_j, partner = own_side ? old_j : old_i;
      for (std::uint32_t p = carry.offsets[owner]; p < carry.offsets[owner + 1]; ++p)
        if (carry.partner[p] == partner) {
          const std::size_t e = list.slot(i, q);
          set_spring(list.springs.data(), e, own_side ? carry.spring[p] : mirrored(carry.spring[p]), width);
          if (with_rolling)
            set_spring(list.springs.data(), e, own_side ? carry.rolling[p] : mirrored(carry.rolling[p]), width, 3);
          break;
        }
    }
  };
  // Rows of different particles fill different slots, so the found rows may
  // be laid in any order: each thread takes those starting in its share of
  // found (a row starts where the previous one ended).
#pragma omp parallel
  {
    const std::size_t threads = omp_get_num_threads(), t = omp_get_thread_num();
    const std::size_t from = found_words * t / threads, to = found_words * (t + 1) / threads;
    for (std::size_t e = 0; e < to; e += 2 + found[e + 1])
      if (e >= from) fill_row(found[e], found.data() + e + 2);
  }
  pad_tail(list);
  measure_touch_width(list);
  measure_live_width(list);
  plan_phases(list);
  list.built_at.assign(positions.begin(), positions.end());
}

}  // namespace blendem
