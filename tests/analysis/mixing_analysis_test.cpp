// The unlike-contact index of a running bed, counted from the neighbor list
// lane by lane, against every pair of beads tested one by one: a stirred bed
// some steps after its list's build, so that some listed pairs have come into
// contact and some have parted since.
#include <gtest/gtest.h>

#include <random>
#include <utility>

#include "blendem/analysis/mixing_analysis.hpp"
#include "blendem/fill/lattice.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

TEST(BedIndices, UnlikeContactsFromTheListAreThoseOfEveryPairTestedOneByOne) {
  Material mat = test::table1_material();
  const Vec3 lo{0, 0, 0}, hi{0.02, 0.04, 0.02};
  Model model = test::model_with(mat, lo, hi);
  test::add_box(model, lo, hi, 0.9, 0.3);
  State state;
  LatticeSpec lattice{{0.0008, 0.0008, 0.0008}, {0.0192, 0.02, 0.0192}, 1.52e-3, 0.05e-3, 2000, 3};
  add_particles(state.particles, model.materials, 0, lattice_positions(lattice));
  initialize(model, state);
  advance(model, state, 400);
  const ParticleStore& p = state.particles;
  const std::size_t n = p.size();
  ASSERT_GT(state.diagnostics.contacts, 200u);

  BedLabels labels;
  labels.bits.resize(n);
  std::mt19937_64 rng(11);
  for (std::size_t i = 0; i < n; ++i) labels.bits[p.id[i]] = static_cast<std::uint8_t>(rng() % 8);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double reach = p.radius[i] + p.radius[j];
      if (norm2(p.position[i] - p.position[j]) < reach * reach) pairs.emplace_back(i, j);
    }
  ASSERT_GT(pairs.size(), 200u);
  const std::vector<MixingRow> rows = mixing_rows(model, state, labels, AnalysisSettings{});
  int checked = 0;
  for (const MixingRow& row : rows) {
    if (row.axis == 3) continue;
    std::vector<bool> is_b(n);
    for (std::size_t i = 0; i < n; ++i) is_b[i] = (labels.bits[p.id[i]] >> row.axis) & 1;
    EXPECT_DOUBLE_EQ(row.unlike_contacts, unlike_contact_index(pairs, is_b)) << "axis " << row.axis;
    EXPECT_GT(row.unlike_contacts, 0.8) << "random labels: about 1";
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

}  // namespace
}  // namespace blendem
