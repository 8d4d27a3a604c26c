// The list build searches once and keeps the rows it finds in a buffer sized
// by the last build (verlet_list.cpp). A fresh list guesses that size and,
// when the rows take more, searches again into a buffer that fits; a reused
// list grows the buffer when a build needs more. Each path must give exactly
// the pairs that an O(N²) search finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "blendem/neighbor/cell_grid.hpp"
#include "blendem/neighbor/verlet_list.hpp"

namespace blendem {
namespace {

constexpr double kRadius = 0.75e-3;  // m

// A jittered cubic lattice with its spacing a bead diameter apart.
std::vector<Vec3> lattice(unsigned seed, int side, double spacing) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.05e-3, 0.05e-3);
  std::vector<Vec3> x;
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i)
        x.push_back({1e-3 + i * spacing + jitter(rng), 1e-3 + j * spacing + jitter(rng),
                     1e-3 + k * spacing + jitter(rng)});
  return x;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const std::vector<Vec3>& x, double skin) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const double reach = 2 * kRadius + skin;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j)
      if (norm2(x[i] - x[j]) < reach * reach) pairs.insert({i, j});
  return pairs;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> listed_pairs(const NeighborList& list) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < list.row_count(); ++i)
    for (std::uint32_t k = 0; k < list.row_length[i]; ++k) pairs.insert({i, list.neighbors[list.slot(i, k)]});
  return pairs;
}

void build(const std::vector<Vec3>& x, double skin, NeighborList& list) {
  CellGrid grid;
  grid.configure({0, 0, 0}, {0.05, 0.05, 0.05}, 2 * kRadius + skin);
  grid.assign(x);
  const std::vector<double> radius(x.size(), kRadius);
  build_neighbor_list(grid, x, radius, skin, {}, SpringCarry{}, list);
}

TEST(ListBuild, AFreshListWithLongRowsSearchesAgainAndFindsEveryPair) {
  // A skin of half a diameter: about 8 pairs a bead, more than the fresh
  // list's guess of 4.
  const std::vector<Vec3> x = lattice(1, 12, 1.5e-3);
  const double skin = 0.75e-3;
  NeighborList list;
  build(x, skin, list);
  const auto want = brute_force_pairs(x, skin);
  EXPECT_GT(want.size(), 6 * x.size());
  EXPECT_EQ(listed_pairs(list), want);
  EXPECT_EQ(list.entry_count(), want.size());
}

TEST(ListBuild, AReusedListGrowsItsBufferWhenTheRowsGetLonger) {
  const std::vector<Vec3> x = lattice(2, 12, 1.5e-3);
  NeighborList list;
  for (double skin : {0.01e-3, 0.3e-3, 0.75e-3, 0.01e-3, 0.75e-3}) {
    build(x, skin, list);
    EXPECT_EQ(listed_pairs(list), brute_force_pairs(x, skin)) << skin;
  }
}

// Each row lists its touching partners first, and each slice's touch width
// is the most touching partners of its rows: no column past it touches at
// the build (the pair kernel skips those columns while they stay apart).
TEST(ListBuild, RowsListTheirTouchingPartnersFirstWithinTheSlicesTouchWidth) {
  const std::vector<Vec3> x = lattice(3, 12, 1.5e-3);  // jittered 0.05 mm about touching: about half touch
  NeighborList list;
  build(x, 0.3e-3, list);
  ASSERT_EQ(list.touch_width.size(), list.slice_count());
  ASSERT_NE(list.view().touch_width, nullptr);
  auto touches = [&](std::uint32_t i, std::uint32_t j) { return norm2(x[i] - x[j]) < 4 * kRadius * kRadius; };
  std::size_t touching = 0, apart = 0, past = 0;
  for (std::size_t s = 0; s < list.slice_count(); ++s) {
    const std::uint32_t width = (list.slice_start[s + 1] - list.slice_start[s]) / kSliceRows;
    std::uint32_t most = 0;
    for (std::uint32_t l = 0; l < kSliceRows; ++l) {
      const std::uint32_t i = list.lane_row[s * kSliceRows + l];
      if (i == kNoRow) continue;
      std::uint32_t t = 0;
      bool seen_apart = false;
      for (std::uint32_t k = 0; k < list.row_length[i]; ++k) {
        const bool touch = touches(i, list.neighbors[list.slot(i, k)]);
        EXPECT_FALSE(touch && seen_apart) << "row " << i << ": a touching partner after one apart";
        seen_apart = seen_apart || !touch;
        t += touch;
        (touch ? touching : apart) += 1;
      }
      most = std::max(most, t);
    }
    EXPECT_EQ(list.touch_width[s], most) << "slice " << s;
    past += width - list.touch_width[s];
  }
  EXPECT_GT(touching, x.size());
  EXPECT_GT(apart, x.size());
  EXPECT_GT(past, 0u);
}

}  // namespace
}  // namespace blendem
