// A rebuild carries each pair's spring from one side only and mirrors it into
// the other entry: every spring must come out bit for bit as it went in, the
// signs of exact zeros included (contacts along the lattice axes have zero
// components, sliding contacts reset to −0 ones), with and without a re-sort.
#include <gtest/gtest.h>

#include <cstring>
#include <map>

#include "blendem/neighbor/rebuild_and_resort.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

using Springs = std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3>;  // by (id, partner id)

// The tangential springs, or with `rolling` the EPSD rolling ones.
Springs springs_by_id(const State& state, bool rolling = false) {
  Springs out;
  const NeighborList& list = state.neighbors;
  for (std::size_t i = 0; i < list.row_count(); ++i)
    for (std::uint32_t k = 0; k < list.row_length[i]; ++k) {
      const std::size_t e = list.slot(i, k);
      out[{state.particles.id[i], state.particles.id[list.neighbors[e]]}] =
          rolling ? list.rolling_spring(e) : list.spring(e);
    }
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A simple cubic lattice of 6³ beads, each overlapping its six neighbours,
// layers of constant z moving along y in alternate directions (the contacts
// along z are sheared in y only), and spreading along x at `spread` (1/s),
// after ten steps. With EPSD the beads spin too (about z, by their index), so
// that the contacts hold rolling springs.
struct Sheared {
  Model model;
  State state;
};
Sheared sheared_lattice(unsigned resort_every, double spread, bool epsd = false) {
  Material mat = test::table1_material();
  mat.friction = 0.05;  // most contacts slide
  mat.rolling_friction = 0.05;
  Sheared s{test::model_with(mat, {0, 0, 0}, {0.03, 0.03, 0.03}), State{}};
  if (epsd) s.model.materials.rolling = RollingModel::epsd, s.model.build_contact_laws();
  s.model.gravity = {0, 0, 0};
  s.model.neighbor.resort_every = resort_every;
  std::vector<Vec3> x;
  const double a = 0.995 * mat.diameter;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) x.push_back({0.005 + a * i, 0.005 + a * j, 0.005 + a * k});
  add_particles(s.state.particles, s.model.materials, 0, x);
  for (std::size_t n = 0; n < x.size(); ++n)  // n % 2: the z index's parity
    s.state.particles.velocity[n] = {spread > 0 ? spread * (x[n].x - 0.0075) : 0.0, n % 2 ? 0.05 : -0.05, 0};
  for (std::size_t n = 0; epsd && n < x.size(); ++n) s.state.particles.angular_velocity[n] = {0, 0, 20.0 * (n % 5)};
  initialize(s.model, s.state);
  for (int k = 0; k < 10; ++k) step(s.model, s.state);
  return s;
}

void expect_rebuild_keeps_springs(unsigned resort_every, bool rolling = false) {
  Sheared s = sheared_lattice(resort_every, 0, rolling);
  const Model& model = s.model;
  State& state = s.state;

  const Springs before = springs_by_id(state, rolling);
  rebuild_neighbors(model, state);
  const Springs after = springs_by_id(state, rolling);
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
  if (!rolling) {  // (the tangential springs: the rolling ones here have no zero components to get wrong)
    EXPECT_GT(positive_zeros, 0u);
    EXPECT_GT(negative_zeros, 0u);
  }
}

// Within a step the list is rebuilt just before the forces, at the same
// positions; then only touching pairs look their springs up
// (build_neighbor_list's touching_only). The forces, torques and springs after
// the next evaluation must be those of a rebuild that carries every spring.
void expect_touching_only_changes_nothing(unsigned resort_every) {
  // Spreading along x: some contacts hold, some open before the rebuild.
  Sheared s = sheared_lattice(resort_every, 20);
  const Model& model = s.model;
  State& state = s.state;
  // As a step's drift would: the beads move on, and the list is rebuilt there.
  for (std::size_t n = 0; n < state.particles.size(); ++n)
    state.particles.position[n] += (5 * model.time_step) * state.particles.velocity[n];

  State carried = state, touching = state;
  auto rebuild = [&](State& s, bool forces_follow) {
    maintain_neighbors(s.particles, s.work.grid, s.neighbors, s.work.spring_carry, model.neighbor.skin,
                       model.neighbor.resort_every, s.rebuilds, INFINITY, forces_follow);
  };
  rebuild(carried, false);
  rebuild(touching, true);
  // The rebuilds differ: the one that carries every spring gave some to pairs now apart.
  std::size_t apart_with_spring = 0, differing = 0;
  for (std::size_t i = 0; i < carried.neighbors.row_count(); ++i)
    for (std::uint32_t k = 0; k < carried.neighbors.row_length[i]; ++k) {
      const std::size_t e = carried.neighbors.slot(i, k);
      const Vec3 s = carried.neighbors.spring(e), t = touching.neighbors.spring(e);
      const Vec3 d = carried.particles.position[i] - carried.particles.position[carried.neighbors.neighbors[e]];
      const double contact = 2 * carried.particles.radius[i];
      apart_with_spring += norm2(s) != 0 && norm2(d) >= contact * contact;
      differing += !(same_bits(s.x, t.x) && same_bits(s.y, t.y) && same_bits(s.z, t.z));
    }
  EXPECT_GT(apart_with_spring, 10u);
  EXPECT_EQ(differing, apart_with_spring);

  compute_forces(model, carried);
  compute_forces(model, touching);
  const Springs a_springs = springs_by_id(carried), b_springs = springs_by_id(touching);
  ASSERT_EQ(a_springs.size(), b_springs.size());
  for (const auto& [pair, s] : a_springs) {
    const Vec3 t = b_springs.at(pair);
    EXPECT_TRUE(same_bits(s.x, t.x) && same_bits(s.y, t.y) && same_bits(s.z, t.z))
        << "pair " << pair.first << "-" << pair.second;
  }
  for (std::size_t i = 0; i < state.particles.size(); ++i) {
    const Vec3 f = carried.particles.force[i], g = touching.particles.force[i];
    const Vec3 t = carried.particles.torque[i], u = touching.particles.torque[i];
    EXPECT_TRUE(same_bits(f.x, g.x) && same_bits(f.y, g.y) && same_bits(f.z, g.z)) << "force of bead " << i;
    EXPECT_TRUE(same_bits(t.x, u.x) && same_bits(t.y, u.y) && same_bits(t.z, u.z)) << "torque of bead " << i;
  }
}

TEST(SpringCarry, RebuildKeepsEverySpringBitForBit) { expect_rebuild_keeps_springs(0); }
TEST(SpringCarry, RebuildWithResortKeepsEverySpringBitForBit) { expect_rebuild_keeps_springs(1); }
// EPSD's rolling springs go with the tangential ones.
TEST(SpringCarry, RebuildKeepsEveryRollingSpringBitForBit) {
  expect_rebuild_keeps_springs(0, true);
  expect_rebuild_keeps_springs(1, true);
}
TEST(SpringCarry, TouchingOnlyLookupsGiveTheSameForces) { expect_touching_only_changes_nothing(0); }
TEST(SpringCarry, TouchingOnlyLookupsGiveTheSameForcesThroughAResort) { expect_touching_only_changes_nothing(1); }

}  // namespace
}  // namespace blendem
