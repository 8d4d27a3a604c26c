// The mixing index of a coarse-grained bed (docs/COARSE_GRAIN.md): cells keep
// the original beads' size, and σr² counts the coarse beads, the units that
// are black or white. Then a random coarse bed gives M = 1 and a separated one
// M = 0, as an original bed does; counting the original beads instead (l³ per
// coarse bead) would cap a perfectly random coarse bed near 1 − 1/n.
#include <gtest/gtest.h>

#include <random>

#include "blendem/analysis/mixing_analysis.hpp"
#include "blendem/fill/lattice.hpp"
#include "blendem/particles/coarse_grain.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

TEST(CoarseIndices, SameCellsAndRandomCoarseBedGivesOne) {
  const double l = 3;
  const Material original = test::table1_material();
  const Material coarse = coarse_material(original, l);
  const double side = cell_side_from_ratio(247, original.diameter);  // 9.41 mm
  const Vec3 lo{0, 0, 0}, hi{6 * side, 6 * side, 6 * side};
  Model model = test::model_with(coarse, lo - Vec3{0.01, 0.01, 0.01}, hi + Vec3{0.01, 0.01, 0.01});
  test::add_box(model, lo, hi, 0.9, 0.3);
  State state;
  LatticeSpec spec{lo + Vec3{2.4e-3, 2.4e-3, 2.4e-3}, hi - Vec3{2.3e-3, 2.3e-3, 2.3e-3}, 4.5e-3 * 1.0001, 0, 0, 1, true};
  add_particles(state.particles, model.materials, 0, lattice_positions(spec));
  const std::size_t n = state.particles.size();
  AnalysisSettings settings;
  settings.reference_diameter = original.diameter;

  BedLabels separated, random;
  separated.bits.resize(n);
  random.bits.resize(n);
  std::mt19937_64 rng(7);
  std::bernoulli_distribution coin(0.5);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 r = state.particles.position[i];
    separated.bits[state.particles.id[i]] = (r.x > 3 * side ? 1 : 0) | (r.y > 3 * side ? 2 : 0) | (r.z > 3 * side ? 4 : 0);
    random.bits[state.particles.id[i]] = (coin(rng) ? 1 : 0) | (coin(rng) ? 2 : 0) | (coin(rng) ? 4 : 0);
  }
  for (const MixingRow& row : mixing_rows(model, state, separated, settings)) {
    EXPECT_NEAR(row.side, side, 1e-12);
    if (row.axis == 3) continue;
    EXPECT_NEAR(row.cells.lacey, 0.0, 0.02) << "axis " << row.axis;
    EXPECT_GT(row.cells.cells_kept, 100u);
  }
  for (const MixingRow& row : mixing_rows(model, state, random, settings)) {
    if (row.axis == 3) continue;
    const CellIndices& c = row.cells;
    EXPECT_GT(c.n_rand, 9.0);  // about 12 coarse beads a cell: the units of σr²
    EXPECT_LT(c.n_rand, 15.0);
    EXPECT_NEAR(c.lacey, 1.0, 3 * c.lacey_std_error) << "axis " << row.axis;
    const double with_original_count = (c.sigma0_2 - c.sigma2) / (c.sigma0_2 - c.sigma0_2 / (l * l * l * c.n_rand));
    EXPECT_LT(with_original_count, 1.0 - 4 * c.lacey_std_error) << "axis " << row.axis;
  }
}

}  // namespace
}  // namespace blendem
