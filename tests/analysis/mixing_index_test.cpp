// The mixing indices on built beds whose answers are known: separated halves,
// random labels, a bed mixed along one axis and not another, the cell size of
// the paper's ratio and the discard rule.
#include "blendem/analysis/mixing_index.hpp"

#include <gtest/gtest.h>

#include <random>

namespace blendem {
namespace {

constexpr double kD = 1.5e-3;
const double kSide = cell_side_from_ratio(247, kD);

// 7³ beads per cell on a regular lattice over a box of `cells` cells a side.
std::vector<Vec3> lattice_bed(double cells) {
  std::vector<Vec3> out;
  const double step = kSide / 7;
  const int n = static_cast<int>(std::floor(cells * 7 + 1e-9));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) out.push_back({(i + 0.5) * step, (j + 0.5) * step, (k + 0.5) * step});
  return out;
}

CellSampling sampling(double cells) { return {{0, 0, 0}, {cells * kSide, cells * kSide, cells * kSide}, kSide, kD}; }

TEST(MixingIndex, PaperRatioGivesTheCellOfSpec) { EXPECT_NEAR(kSide, 9.41e-3, 0.005e-3); }

TEST(MixingIndex, SeparatedHalvesGiveZero) {
  const std::vector<Vec3> bed = lattice_bed(6);
  std::vector<bool> upper(bed.size());
  for (std::size_t i = 0; i < bed.size(); ++i) upper[i] = bed[i].z > 3 * kSide;
  const CellIndices m = cell_indices(bed, upper, sampling(6));
  EXPECT_EQ(m.cells_kept, 216u);
  EXPECT_NEAR(m.lacey, 0.0, 1e-12);
  EXPECT_NEAR(m.kramer, 0.0, 1e-12);
  EXPECT_NEAR(m.ashton_valentin, 0.0, 1e-12);
  EXPECT_NEAR(m.rsd, 1.0, 1e-12);  // σ = σ0 = y = 0.5
  EXPECT_NEAR(m.n_rand, 343.0, 1e-12);
}

TEST(MixingIndex, RandomLabelsGiveOneWithinThreeStandardErrors) {
  const std::vector<Vec3> bed = lattice_bed(6);
  for (std::uint64_t seed : {1, 2, 3}) {
    std::mt19937_64 rng(seed);
    std::bernoulli_distribution coin(0.5);
    std::vector<bool> b(bed.size());
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = coin(rng);
    const CellIndices m = cell_indices(bed, b, sampling(6));
    EXPECT_NEAR(m.lacey, 1.0, 3 * m.lacey_std_error) << "seed " << seed;
    EXPECT_GT(m.lacey_std_error, 0.0);
    EXPECT_NEAR(m.kramer, 1.0, 0.1);
    EXPECT_NEAR(m.ashton_valentin, 1.0, 0.1);
    EXPECT_NEAR(m.rsd, std::sqrt(0.25 / 343) / 0.5, 0.3 * std::sqrt(0.25 / 343) / 0.5);
  }
}

TEST(MixingIndex, MixedAcrossXSegregatedAlongZ) {
  const std::vector<Vec3> bed = lattice_bed(6);
  std::mt19937_64 rng(9);
  std::bernoulli_distribution coin(0.5);
  std::vector<bool> x_labels(bed.size()), z_labels(bed.size());
  for (std::size_t i = 0; i < bed.size(); ++i) {
    x_labels[i] = coin(rng);             // the x classification has mixed
    z_labels[i] = bed[i].z > 3 * kSide;  // the z classification has not moved
  }
  const CellIndices mx = cell_indices(bed, x_labels, sampling(6)), mz = cell_indices(bed, z_labels, sampling(6));
  EXPECT_NEAR(mx.lacey, 1.0, 3 * mx.lacey_std_error);
  EXPECT_NEAR(mz.lacey, 0.0, 1e-12);
}

TEST(MixingIndex, UndefinedWithoutKeptCells) {
  const std::vector<Vec3> bed = lattice_bed(6);
  std::vector<bool> b(bed.size(), false);
  EXPECT_TRUE(std::isnan(cell_indices(bed, b, sampling(6)).lacey));  // one type only
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = i % 2;
  CellSampling loose = sampling(6);
  loose.packing = 1.0;
  loose.keep_fraction = 1.0;  // no cell is that full
  const CellIndices m = cell_indices(bed, b, loose);
  EXPECT_EQ(m.cells_kept, 0u);
  EXPECT_TRUE(std::isnan(m.lacey));
}

TEST(MixingIndex, UnderFilledCellsAreDiscarded) {
  // 6.5 cells a side: the outer half-filled layer of cells falls below 70% of close packing.
  const std::vector<Vec3> bed = lattice_bed(6.5);
  std::vector<bool> b(bed.size());
  for (std::size_t i = 0; i < bed.size(); ++i) b[i] = i % 2;
  const CellIndices m = cell_indices(bed, b, sampling(6.5));
  EXPECT_EQ(m.cells_total, 343u);
  EXPECT_EQ(m.cells_kept, 216u);
  // With the rule off every non-empty cell counts.
  CellSampling all = sampling(6.5);
  all.keep_fraction = 0;
  EXPECT_EQ(cell_indices(bed, b, all).cells_kept, 343u);
}

TEST(MixingIndex, UnlikeContactsZeroWhenSeparatedOneWhenRandom) {
  const std::vector<Vec3> bed = lattice_bed(6);
  const int n = 42;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // lattice neighbours
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::size_t a = (static_cast<std::size_t>(k) * n + j) * n + i;
        if (i + 1 < n) pairs.push_back({a, a + 1});
        if (j + 1 < n) pairs.push_back({a, a + n});
        if (k + 1 < n) pairs.push_back({a, a + n * n});
      }
  std::vector<bool> halves(bed.size()), random(bed.size());
  std::mt19937_64 rng(4);
  std::bernoulli_distribution coin(0.5);
  for (std::size_t i = 0; i < bed.size(); ++i) halves[i] = bed[i].z > 3 * kSide, random[i] = coin(rng);
  // Separated: only the n² contacts across the interface are unlike.
  EXPECT_NEAR(unlike_contact_index(pairs, halves), (n * n / static_cast<double>(pairs.size())) / 0.5, 1e-12);
  EXPECT_LT(unlike_contact_index(pairs, halves), 0.05);
  EXPECT_NEAR(unlike_contact_index(pairs, random), 1.0, 0.02);
}

// A bed built cell by cell, its indices worked out by hand (SPEC §6): five
// cells in a row along x, four of them full (7³ = 343 beads on a lattice,
// above the keep threshold of 0.7 · 0.74 · 247 · 6/π = 244.4) holding 50,
// 120, 200 and 300 beads of type B, and a fifth with 100 beads, all B, which
// is discarded from the cells but counts in the overall share y.
TEST(MixingIndex, AHandBuiltBedGivesTheHandComputedIndices) {
  const int kB[4] = {50, 120, 200, 300};
  const double step = kSide / 7;
  std::vector<Vec3> bed;
  std::vector<bool> is_b;
  for (int c = 0; c < 5; ++c) {
    int placed = 0;
    for (int k = 0; k < 7; ++k)
      for (int j = 0; j < 7; ++j)
        for (int i = 0; i < 7; ++i) {
          if (c == 4 && placed == 100) continue;
          bed.push_back({c * kSide + (i + 0.5) * step, (j + 0.5) * step, (k + 0.5) * step});
          is_b.push_back(c == 4 || placed < kB[c]);
          ++placed;
        }
  }
  ASSERT_EQ(bed.size(), 1472u);
  const CellSampling s{{0, 0, 0}, {5 * kSide, kSide, kSide}, kSide, kD};
  const CellIndices m = cell_indices(bed, is_b, s);
  EXPECT_EQ(m.cells_total, 5u);
  ASSERT_EQ(m.cells_kept, 4u);
  // By hand: y = 770 / 1472; y_i = b_i / 343; σ² = ¼ Σ (y_i − y)²;
  // σ0² = y (1 − y); σr² = σ0² / 343.
  const double y = 770.0 / 1472.0;
  EXPECT_DOUBLE_EQ(m.y, y);
  EXPECT_DOUBLE_EQ(m.n_rand, 343.0);
  double sigma2 = 0;
  for (int b : kB) sigma2 += (b / 343.0 - y) * (b / 343.0 - y) / 4;
  const double sigma0_2 = y * (1 - y), sigmar_2 = sigma0_2 / 343;
  // The same numbers worked out on paper, to five digits.
  EXPECT_NEAR(y, 0.523098, 1e-6);
  EXPECT_NEAR(sigma2, 0.0748914, 1e-7);
  EXPECT_NEAR(sigma0_2, 0.249466, 1e-6);
  EXPECT_NEAR(m.sigma2, sigma2, 1e-15);
  EXPECT_NEAR(m.sigma0_2, sigma0_2, 1e-15);
  EXPECT_NEAR(m.sigmar_2, sigmar_2, 1e-17);
  // Lacey M = (σ0² − σ²)/(σ0² − σr²) = 0.701840: an intermediate state.
  EXPECT_NEAR(m.lacey, 0.701840, 1e-6);
  EXPECT_NEAR(m.lacey, (sigma0_2 - sigma2) / (sigma0_2 - sigmar_2), 1e-14);
  // Its standard error σ² · √(2/(n − 1)) with n = 4 cells: 0.0611486 for σ²,
  // 0.245834 for M.
  EXPECT_NEAR(m.sigma2_std_error, sigma2 * std::sqrt(2.0 / 3.0), 1e-15);
  EXPECT_NEAR(m.sigma2_std_error, 0.0611486, 1e-7);
  EXPECT_NEAR(m.lacey_std_error, 0.245834, 1e-6);
  // Kramer (σ0 − σ)/(σ0 − σr) = 0.477893; Ashton–Valentin
  // (ln σ0² − ln σ²)/(ln σ0² − ln σr²) = 0.206122; RSD σ / y = 0.523158.
  EXPECT_NEAR(m.kramer, 0.477893, 1e-6);
  EXPECT_NEAR(m.ashton_valentin, 0.206122, 1e-6);
  EXPECT_NEAR(m.rsd, 0.523158, 1e-6);
}

}  // namespace
}  // namespace blendem
