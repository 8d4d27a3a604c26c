// The re-sort's order (CellGrid::morton_order): the particles cell by cell,
// the cells along the Morton curve, each cell's particles in index order.
// The reference interleaves the bits one at a time, not with spread_bits'
// masks, and sorts every cell of the grid, empty or not.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "blendem/neighbor/cell_grid.hpp"

namespace blendem {
namespace {

std::uint64_t interleaved(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  std::uint64_t key = 0;
  for (int bit = 0; bit < 21; ++bit)
    key |= ((x >> bit) & 1) << (3 * bit) | ((y >> bit) & 1) << (3 * bit + 1) | ((z >> bit) & 1) << (3 * bit + 2);
  return key;
}

std::vector<std::uint32_t> reference_order(const CellGrid& g, const std::vector<Vec3>& x) {
  std::vector<std::uint32_t> index(x.size());
  std::iota(index.begin(), index.end(), 0u);
  auto key = [&](std::uint32_t i) {
    int cx, cy, cz;
    g.cell_coords(x[i], cx, cy, cz);
    return interleaved(cx, cy, cz);
  };
  std::stable_sort(index.begin(), index.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  return index;
}

// An elongated box (cells of unequal counts a side, as in a mixer's trough)
// half filled: most cells empty, some holding several particles, some
// particles outside the domain (they fall in edge cells).
TEST(CellGrid, MortonOrderTakesTheFilledCellsAlongTheCurveAndKeepsEachCellsOrder) {
  CellGrid g;
  g.configure({0, 0, 0}, {0.05, 0.021, 0.013}, 1e-3);
  ASSERT_GT(g.nx, g.ny);
  ASSERT_GT(g.ny, g.nz);
  ASSERT_GT(g.nz, 8);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-0.001, 0.051), uy(0, 0.021), uz(0, 0.0065);
  std::vector<Vec3> x(6000);
  for (Vec3& r : x) r = {ux(rng), uy(rng), uz(rng)};
  g.assign(x);
  const std::vector<std::uint32_t> order = g.morton_order();
  EXPECT_EQ(order, reference_order(g, x));
}

TEST(CellGrid, MortonOrderOfNoParticlesIsEmpty) {
  CellGrid g;
  g.configure({0, 0, 0}, {0.01, 0.01, 0.01}, 1e-3);
  g.assign(std::vector<Vec3>{});
  EXPECT_TRUE(g.morton_order().empty());
}

}  // namespace
}  // namespace blendem
