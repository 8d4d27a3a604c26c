// A rebuild carries each pair's spring from one side only and mirrors it into
// the other entry: every spring must come out bit for bit as it went in, the
// signs of exact zeros included (contacts along the lattice axes have zero
// components, sliding contacts reset to −0 ones), with and without a re-sort.
#include <gtest/gtest.h>

#include <cstring>
#include <map>

#include "support/scenario.hpp"

namespace blendem {
namespace {

using Springs = std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3>;  // by (id, partner id)

Springs springs_by_id(const State& state) {
  Springs out;
  const NeighborList& list = state.neighbors;
  for (std::size_t i = 0; i < list.row_count(); ++i)
    for (std::uint32_t k = 0; k < list.row_length[i]; ++k) {
      const std::size_t e = list.slot(i, k);
      out[{state.particles.id[i], state.particles.id[list.neighbors[e]]}] = list.spring(e);
    }
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_rebuild_keeps_springs(unsigned resort_every) {
  Material mat = test::table1_material();
  mat.friction = 0.05;  // most contacts slide
  Model model = test::model_with(mat, {0, 0, 0}, {0.03, 0.03, 0.03});
  model.gravity = {0, 0, 0};
  model.neighbor.resort_every = resort_every;
  State state;
  // A simple cubic lattice, each bead overlapping its six neighbours, layers
  // of constant z moving along y in alternate directions: the contacts along z
  // are sheared in y only.
  std::vector<Vec3> x;
  const double a = 0.995 * mat.diameter;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) x.push_back({0.005 + a * i, 0.005 + a * j, 0.005 + a * k});
  add_particles(state.particles, model.materials, 0, x);
  for (std::size_t n = 0; n < x.size(); ++n) state.particles.velocity[n] = {0, n % 2 ? 0.05 : -0.05, 0};  // n % 2: the z index's parity
  initialize(model, state);
  for (int s = 0; s < 10; ++s) step(model, state);

  const Springs before = springs_by_id(state);
  rebuild_neighbors(model, state);
  const Springs after = springs_by_id(state);
  ASSERT_EQ(before.size(), after.size());
  std::size_t positive_zeros = 0, negative_zeros = 0, live = 0;
  for (const auto& [pair, s] : before) {
    const Vec3 t = after.at(pair);
    EXPECT_TRUE(same_bits(s.x, t.x) && same_bits(s.y, t.y) && same_bits(s.z, t.z))
        << "pair " << pair.first << "-" << pair.second;
    if (norm2(s) == 0) continue;
    ++live;
    for (double c : {s.x, s.y, s.z}) {
      positive_zeros += c == 0 && !std::signbit(c);
      negative_zeros += c == 0 && std::signbit(c);
    }
  }
  // The cases the mirror must get right did occur.
  EXPECT_GT(live, 300u);
  EXPECT_GT(positive_zeros, 0u);
  EXPECT_GT(negative_zeros, 0u);
}

TEST(SpringCarry, RebuildKeepsEverySpringBitForBit) { expect_rebuild_keeps_springs(0); }
TEST(SpringCarry, RebuildWithResortKeepsEverySpringBitForBit) { expect_rebuild_keeps_springs(1); }

}  // namespace
}  // namespace blendem
