// The indices of a mixture's components on beds whose answers are known:
// pure cells, cells of equal volume shares but unequal numbers (the volume
// share is what counts), a computed σ², the thread count, and the vertical
// segregation index of layered and alternating beds.
#include "blendem/analysis/component_mixing.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

namespace blendem {
namespace {

constexpr double kSide = 10e-3;

// Cells along x of one side each; `a` (type 0) and `b` (type 1) beads of the
// radii given in cell k, set on a small grid inside it.
struct Bed {
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<std::uint16_t> type;
  void add_cell(int k, int a, double ra, int b, double rb) {
    int slot = 0;
    auto put = [&](int count, double r, std::uint16_t t) {
      for (int i = 0; i < count; ++i, ++slot) {
        position.push_back({(k + 0.1 + 0.08 * (slot % 10)) * kSide, (0.1 + 0.08 * (slot / 10)) * kSide, 0.5 * kSide});
        radius.push_back(r);
        type.push_back(t);
      }
    };
    put(a, ra, 0);
    put(b, rb, 1);
  }
};

CellSampling sampling(int cells) {
  CellSampling s{{0, 0, 0}, {cells * kSide, kSide, kSide}, kSide, 1e-3};
  s.keep_fraction = 1e-9;  // every cell with a bead counts
  return s;
}

TEST(ComponentMixing, PureCellsGiveZero) {
  Bed bed;
  for (int k = 0; k < 6; ++k) bed.add_cell(k, k < 3 ? 20 : 0, 1e-3, k < 3 ? 0 : 20, 1e-3);
  const ComponentCells cells = count_component_cells(bed.position, bed.radius, bed.type, 2, sampling(6));
  for (std::size_t c = 0; c < 2; ++c) {
    const CellIndices m = component_indices(cells, c, sampling(6));
    EXPECT_EQ(m.cells_kept, 6u);
    EXPECT_DOUBLE_EQ(m.y, 0.5);
    EXPECT_NEAR(m.lacey, 0.0, 1e-12);
  }
}

// One bead of radius 2 holds the volume of eight of radius 1: cells of one
// big a and eight small b, and of eight small a and one big b, are all of
// volume share ½ (mixed, M = 1) though their number shares are 1/9 and 8/9.
TEST(ComponentMixing, TheVolumeShareCountsNotTheNumber) {
  Bed bed;
  for (int k = 0; k < 6; ++k)
    if (k % 2)
      bed.add_cell(k, 1, 2e-3, 8, 1e-3);
    else
      bed.add_cell(k, 8, 1e-3, 1, 2e-3);
  const ComponentCells cells = count_component_cells(bed.position, bed.radius, bed.type, 2, sampling(6));
  const CellIndices m = component_indices(cells, 1, sampling(6));
  EXPECT_DOUBLE_EQ(m.y, 0.5);
  EXPECT_NEAR(m.sigma2, 0.0, 1e-18);
  EXPECT_NEAR(m.lacey, 1.0 + m.sigmar_2 / (m.sigma0_2 - m.sigmar_2), 1e-12);  // σ² = 0: M = σ0²/(σ0² − σr²)
  EXPECT_DOUBLE_EQ(m.n_rand, 9.0);
}

// Volume shares of b of ¼ and ¾ in alternate cells: p = ½, σ² = 1/16,
// σ0² = ¼, σr² = ¼/n̄ with n̄ = 4 beads a cell: M = (¼ − 1/16)/(¼ − 1/16) = 1.
// With 8 beads a cell (two of each radius set): n̄ = 8, M = 0.1875/0.21875.
TEST(ComponentMixing, LaceyOfComputedShares) {
  Bed bed;
  for (int k = 0; k < 4; ++k) bed.add_cell(k, k % 2 ? 3 : 1, 1e-3, k % 2 ? 1 : 3, 1e-3);
  CellIndices m = component_indices(count_component_cells(bed.position, bed.radius, bed.type, 2, sampling(4)), 1,
                                    sampling(4));
  EXPECT_DOUBLE_EQ(m.y, 0.5);
  EXPECT_NEAR(m.sigma2, 1.0 / 16, 1e-15);
  EXPECT_NEAR(m.lacey, 1.0, 1e-12);
  Bed twice;
  for (int k = 0; k < 4; ++k) twice.add_cell(k, k % 2 ? 6 : 2, 1e-3, k % 2 ? 2 : 6, 1e-3);
  m = component_indices(count_component_cells(twice.position, twice.radius, twice.type, 2, sampling(4)), 1,
                        sampling(4));
  EXPECT_NEAR(m.lacey, (0.25 - 1.0 / 16) / (0.25 - 0.25 / 8), 1e-12);
  EXPECT_NEAR(m.lacey_std_error, (1.0 / 16) * std::sqrt(2.0 / 3) / (0.25 - 0.25 / 8), 1e-12);
}

// A cell of one coarse bead holds the solids of eight fine ones: the discard
// rule goes by volume, so the coarse cells count as the fine ones do (by
// count, with 7.2 beads the least, only the fine cells would).
TEST(ComponentMixing, CellsAreKeptByTheirSolidsVolume) {
  Bed bed;
  for (int k = 0; k < 6; ++k) bed.add_cell(k, k < 3 ? 8 : 0, 1e-3, k < 3 ? 0 : 1, 2e-3);
  CellSampling s{{0, 0, 0}, {6 * kSide, kSide, kSide}, kSide, 2e-3};
  s.keep_fraction = 0.03, s.packing = 1;  // keep 3e-8 m³ of the 1e-6 m³ cell (8 fine beads: 3.35e-8)
  const CellIndices m =
      component_indices(count_component_cells(bed.position, bed.radius, bed.type, 2, s), 1, s);
  EXPECT_EQ(m.cells_kept, 6u);
  EXPECT_NEAR(m.lacey, 0.0, 1e-12);
  s.keep_fraction = 0.04;  // 4e-8 m³: none
  EXPECT_EQ(component_indices(count_component_cells(bed.position, bed.radius, bed.type, 2, s), 1, s).cells_kept, 0u);
}

TEST(ComponentMixing, OneComponentOrNoneIsUndefined) {
  Bed bed;
  for (int k = 0; k < 3; ++k) bed.add_cell(k, 5, 1e-3, 0, 1e-3);
  const ComponentCells cells = count_component_cells(bed.position, bed.radius, bed.type, 2, sampling(3));
  EXPECT_TRUE(std::isnan(component_indices(cells, 0, sampling(3)).lacey));
  EXPECT_TRUE(std::isnan(component_indices(cells, 1, sampling(3)).lacey));
}

TEST(ComponentMixing, SumsDoNotDependOnTheThreads) {
  Bed bed;
  for (int k = 0; k < 8; ++k) bed.add_cell(k, 3 + k, 1e-3 * (1 + 0.1 * k), 40 - 3 * k, 0.7e-3 + 0.05e-3 * k);
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const CellIndices one =
      component_indices(count_component_cells(bed.position, bed.radius, bed.type, 2, sampling(8)), 0, sampling(8));
  omp_set_num_threads(3);
  const CellIndices three =
      component_indices(count_component_cells(bed.position, bed.radius, bed.type, 2, sampling(8)), 0, sampling(8));
  omp_set_num_threads(before);
  EXPECT_EQ(one.lacey, three.lacey);
  EXPECT_EQ(one.y, three.y);
}

TEST(VerticalSegregation, LayersAndAlternation) {
  const std::size_t n = 100;
  std::vector<double> height(2 * n);
  std::vector<std::uint16_t> top(2 * n), bottom(2 * n), alternate(2 * n);
  for (std::size_t i = 0; i < 2 * n; ++i) {
    height[i] = 0.001 * i;
    top[i] = i >= n ? 1 : 0;
    bottom[i] = i < n ? 1 : 0;
    alternate[i] = i % 2;
  }
  EXPECT_NEAR(vertical_segregation(height, top, 1), 1.0, 1e-12);
  EXPECT_NEAR(vertical_segregation(height, top, 0), -1.0, 1e-12);
  EXPECT_NEAR(vertical_segregation(height, bottom, 1), -1.0, 1e-12);
  // The odd heights lie 0.5 steps above the mean; the top n lie n/2 above it.
  EXPECT_NEAR(vertical_segregation(height, alternate, 1), 1.0 / n, 1e-12);
  EXPECT_TRUE(std::isnan(vertical_segregation(height, alternate, 2)));
}

}  // namespace
}  // namespace blendem
