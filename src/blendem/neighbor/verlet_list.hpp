#pragma once
// Half Verlet neighbor list with a skin: each pair is listed once, in the row
// of its lower array index. It is kept in slices of kSliceRows rows, one row
// (particle) a lane. Within a slice the entries are stored column by column:
// slot `slice_start[s] + k·kSliceRows + lane` is the k-th partner of the row in
// that lane. So the pair kernel takes the k-th entries of a slice's rows as one
// vector (one SIMD lane a row, one GPU thread a row later); each row sums its
// own contacts in its own order, and the reactions go to the partners lane by
// lane after each column (pair_phase.cpp runs blocks that share no partner
// together, so the sums come in an order fixed by the list alone). A slice is
// as wide as its longest row; shorter rows are padded with slots whose partner
// is the row itself, which the kernels skip. To keep that padding small, the
// rows of each window of kLaneWindow consecutive particles are dealt to the
// window's lanes longest first.
//
// Each entry carries the history of its contact, seen from the row, stored
// likewise by component ([slice][k][component][lane]), so that a lane's
// components are unit-stride vectors. The law gives the history its width
// (NeighborList::history_width): the tangential spring (x, y, z), and with
// the EPSD rolling resistance its rolling spring after it (x, y, z). The
// partner's side is its exact negative (both sides would evaluate the same
// expressions with the normal reversed), so it is not stored.
#include <cstdint>
#include <span>
#include <vector>

#include "blendem/core/host_device.hpp"
#include "blendem/core/vec3.hpp"
#include "blendem/neighbor/cell_grid.hpp"

namespace blendem {

inline constexpr std::uint32_t kSliceRows = 16;
// Rows are dealt to lanes within windows of this many particles (whole slices;
// a window never spans two of the step's blocks).
inline constexpr std::uint32_t kLaneWindow = 256;
static_assert(kLaneWindow % kSliceRows == 0);
inline constexpr std::uint32_t kNoRow = 0xFFFFFFFFu;  // a lane past the last particle

// Plain pointers into a list, what the kernels take.
struct ListView {
  const std::uint32_t* __restrict row_length;
  const std::uint32_t* __restrict row_lane;    // per row: its lane, slice · kSliceRows + lane
  const std::uint32_t* __restrict lane_row;    // per lane: its row, or kNoRow
  const std::uint32_t* __restrict slice_start;
  const std::uint32_t* __restrict neighbors;
  double* __restrict springs;
  // Doubles of history per slot: kTangentialHistory, or kRollingHistory with
  // the EPSD rolling spring.
  unsigned history_width;
  // Per slice: its columns from this one on held no touching pair at the
  // build (null: unknown, every column may touch).
  const std::uint32_t* __restrict touch_width;
  // Per slice: its columns from this one on hold zero springs, a bound that
  // the kernels keep as they go (null: unknown, every column may hold one).
  std::uint32_t* __restrict live_width;
};

BLENDEM_HD inline std::size_t slot_of(const std::uint32_t* row_lane, const std::uint32_t* slice_start,
                                      std::size_t row, std::uint32_t k) {
  const std::uint32_t lane = row_lane[row];
  return slice_start[lane / kSliceRows] + static_cast<std::size_t>(k) * kSliceRows + lane % kSliceRows;
}
// A slot's history: the tangential spring (m), and after it, with the EPSD
// rolling resistance, the rolling spring (N·m).
inline constexpr unsigned kTangentialHistory = 3;
inline constexpr unsigned kRollingHistory = 6;
// Index of component c (0 .. width − 1) of slot e's history.
BLENDEM_HD inline std::size_t spring_index(std::size_t e, unsigned c, unsigned width) {
  const std::size_t lane = e % kSliceRows;
  return width * (e - lane) + c * kSliceRows + lane;
}
// The three components of slot e's history from component `first` on
// (0: the tangential spring; 3: the rolling spring).
BLENDEM_HD inline Vec3 spring_at(const double* springs, std::size_t e, unsigned width, unsigned first = 0) {
  return {springs[spring_index(e, first, width)], springs[spring_index(e, first + 1, width)],
          springs[spring_index(e, first + 2, width)]};
}
BLENDEM_HD inline void set_spring(double* springs, std::size_t e, Vec3 s, unsigned width, unsigned first = 0) {
  springs[spring_index(e, first, width)] = s.x, springs[spring_index(e, first + 1, width)] = s.y,
  springs[spring_index(e, first + 2, width)] = s.z;
}

struct NeighborList {
  std::vector<std::uint32_t> row_length;   // N: entries of each row
  std::vector<std::uint32_t> row_lane;     // N: each row's lane (slice · kSliceRows + lane)
  std::vector<std::uint32_t> lane_row;     // slices · kSliceRows: each lane's row, or kNoRow
  std::vector<std::uint32_t> slice_start;  // slices + 1: first slot of each slice
  std::vector<std::uint32_t> neighbors;    // per slot: partner's array index (padding: the row itself)
  // history_width per slot: the tangential spring (m), then the rolling
  // spring (N·m) with EPSD; zero when not in contact.
  std::vector<double> springs;
  unsigned history_width = kTangentialHistory;
  // Per slice: the most touching pairs any of its rows had at the build
  // (each row lists those first), so that the kernel may skip the columns
  // after them that are still apart. Empty when unknown (set_rows).
  std::vector<std::uint32_t> touch_width;
  // Per slice: its columns from this one on hold zero springs (never less
  // than its touch width), so that the kernel's test of a column past the
  // touch width need not read them. The kernels lower and raise it as pairs
  // open and close; the builds measure it.
  std::vector<std::uint32_t> live_width;
  std::vector<Vec3> built_at;              // positions when the list was built
  double skin = 0;                         // m
  std::size_t entries = 0;                 // listed pairs, each once (padding not counted)
  // The step's blocks (kReduceBlock rows each) in phases: the blocks of one
  // phase add into disjoint particles (plan_phases, pair_phase_plan.hpp).
  std::vector<std::uint32_t> phase_start;   // phases + 1 offsets into phase_blocks
  std::vector<std::uint32_t> phase_blocks;  // block indices, phase by phase
  // For phase_blocks[k]: the blocks that must be done before it starts (the
  // last earlier writer of each particle block it adds into), in
  // after[after_start[k] .. after_start[k + 1]).
  std::vector<std::uint32_t> after_start;
  std::vector<std::uint32_t> after;
  // For phase_blocks[k]: the particle blocks it is the first to add into,
  // which it zeroes before it starts, in firsts[firsts_start[k] .. [k + 1]).
  std::vector<std::uint32_t> firsts_start;
  std::vector<std::uint32_t> firsts;
  // The runs of phase_blocks that one thread takes whole, in order: the
  // positions run_start[u] .. [u + 1] (consecutive blocks; one block a run
  // on small lists).
  std::vector<std::uint32_t> run_start;
  // Scratch of build_neighbor_list, kept from build to build so that no build
  // allocates it afresh: the rows its search found.
  std::vector<std::uint32_t> found;
  std::vector<std::uint8_t> row_touching;  // per row: its touching pairs at the build (255: that many or more)

  std::size_t entry_count() const { return entries; }
  std::size_t row_count() const { return row_length.size(); }
  std::size_t slice_count() const { return slice_start.empty() ? 0 : slice_start.size() - 1; }
  std::size_t phase_count() const { return phase_start.empty() ? 0 : phase_start.size() - 1; }
  std::size_t slot(std::size_t row, std::uint32_t k) const {
    return slot_of(row_lane.data(), slice_start.data(), row, k);
  }
  Vec3 spring(std::size_t slot) const { return spring_at(springs.data(), slot, history_width); }
  // The rolling spring of a slot (zero without one).
  Vec3 rolling_spring(std::size_t slot) const {
    return history_width == kRollingHistory ? spring_at(springs.data(), slot, history_width, 3) : Vec3{};
  }
  bool holds_history(std::size_t slot) const { return norm2(spring(slot)) != 0 || norm2(rolling_spring(slot)) != 0; }
  ListView view() {
    return {row_length.data(), row_lane.data(),    lane_row.data(),
            slice_start.data(), neighbors.data(),   springs.data(),  history_width,
            touch_width.size() == slice_count() ? touch_width.data() : nullptr,
            live_width.size() == slice_count() ? live_width.data() : nullptr};
  }
  std::size_t bytes() const;
};

// Lays out rows given as compressed rows (offsets[i] .. offsets[i + 1] of
// `partner`, `spring` and, with a rolling history, `rolling`) as `list`'s
// slices, of the list's history width; built_at and skin are left alone.
// For tests and for reading a checkpoint, which keeps the compressed form.
// With each row's touching pairs at the build (`touching`, one per row), the
// rows take the lanes and the slices the touch widths that the build gave
// them, and so every sum its order: what a resumed run needs to stay bitwise
// on the uninterrupted one. Without, the lanes are dealt by length alone.
void set_rows(std::span<const std::uint32_t> offsets, std::span<const std::uint32_t> partner,
              std::span<const Vec3> spring, NeighborList& list, std::span<const std::uint8_t> touching = {},
              std::span<const Vec3> rolling = {});

// Each row's touching pairs at its build, found again from the positions the
// list was built at by the build's own test (255: that many or more).
std::vector<std::uint8_t> touching_at_build(std::span<const std::uint32_t> offsets,
                                            std::span<const std::uint32_t> partner, std::span<const Vec3> built_at,
                                            std::span<const double> radius);

// The live springs of a list (those not zero), row by row, taken out before the
// list is rebuilt in place: only they need carrying over, and only from one
// side of each pair (the lower index's; the other entry's is its mirror), a
// quarter of the list's entries. Kept from rebuild to rebuild so that its
// arrays are reused.
struct SpringCarry {
  std::vector<std::uint32_t> offsets;  // N + 1 of the list they came from; empty when there is none
  std::vector<std::uint32_t> partner;  // the partner's array index in that list (above the row's)
  std::vector<Vec3> spring;            // m
  std::vector<Vec3> rolling;           // N·m, the rolling springs (empty without a rolling history)
  std::size_t bytes() const;
};

// Copies the live springs of `list` into `carry`, each pair's once.
void collect_springs(const NeighborList& list, SpringCarry& carry);

// Of a pair of beads (by id), the one whose rank evaluates the pair and keeps
// its history when the two are on different ranks: one of the two by a hash
// of both ids (the same whichever side asks), so that the pairs across a cut
// fall to either side about evenly. (The lower id instead gave every pair of a
// cut across the order of the ids to one side: the lattice-filled beds' ids
// rise along the cut's axis: on the 100 000 bed at 2 ranks the cut's 5 000
// pairs all went to rank 0, which listed 7.2% more pairs than rank 1; 4.6%
// with the hash, the rest the bed's own.)
BLENDEM_HD inline std::uint32_t pair_keeper(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
  const std::uint64_t h = ((static_cast<std::uint64_t>(lo) << 32) | hi) * 0x9E3779B97F4A7C15ull;
  return (h >> 63) != 0 ? hi : lo;
}

// A rank's part (parallel/): its first `owned` beads are its own, the rest
// ghosts of other ranks' beads. A pair of an owned bead and a ghost is listed
// only when the owned bead is the pair's keeper (the ghost's owner lists the
// others) and a pair of two ghosts not at all, so that each pair's force and
// history are on one rank alone: the one that owns its keeper.
// `owned` = SIZE_MAX (the default): one process, every pair listed.
struct GhostPairs {
  std::size_t owned = static_cast<std::size_t>(-1);
  std::span<const std::uint32_t> id;
  bool listed(std::size_t i, std::size_t j) const {
    return j < owned || (i < owned && pair_keeper(id[i], id[j]) == id[i]);
  }
};

// Builds `list` for `positions` (radius per particle; a pair is listed when the
// gap is below `skin`), reusing its arrays. The springs of `carry` are carried
// to the new entries of the same pairs; `old_index[i]` is the index that
// particle i had when they were collected (identity when empty: the particles
// were not re-sorted in between). With `touching_only` the caller promises
// that the next force evaluation is at these positions, which zeroes the
// springs of the pairs apart: then only touching pairs look theirs up (the
// kernel's own test, so the results are the same bit for bit). `ghosts`:
// which pairs of a rank's part are its own (GhostPairs).
void build_neighbor_list(const CellGrid& grid, std::span<const Vec3> positions, std::span<const double> radius,
                         double skin, std::span<const std::uint32_t> old_index, const SpringCarry& carry,
                         NeighborList& list, bool touching_only = false, const GhostPairs& ghosts = {});

}  // namespace blendem
