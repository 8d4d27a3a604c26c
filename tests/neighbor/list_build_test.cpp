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

}  // namespace
}  // namespace blendem
