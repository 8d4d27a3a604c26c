// A state split across ranks in one process (parallel/): each rank's own beads
// feel the forces they feel in one process (to round-off: the sums come in
// another order), the split gathers back to the whole bit for bit, and ranks
// stepped in lockstep follow one process, migrating beads with their springs
// and wall slots and never losing or doubling one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "blendem/fill/lattice.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/neighbor/list_layout.hpp"
#include "blendem/parallel/split_state.hpp"
#include "blendem/parallel/step_ranks.hpp"
#include "support/paddle_box.hpp"

namespace blendem {
namespace {

// By id: where each bead is in a store.
std::map<std::uint32_t, std::size_t> index_by_id(const ParticleStore& p, std::size_t count) {
  std::map<std::uint32_t, std::size_t> at;
  for (std::size_t i = 0; i < count; ++i) at[p.id[i]] = i;
  return at;
}

std::size_t live_springs(const NeighborList& list) {
  SpringCarry carry;
  collect_springs(list, carry);
  return carry.offsets.empty() ? 0 : carry.offsets.back();
}

TEST(SplitState, EachRanksBeadsFeelTheForcesOfOneProcessToRoundOff) {
  const test::PaddleBox& box = test::stirred_box();
  ASSERT_GT(live_springs(box.state.neighbors), 1000u) << box.state.diagnostics.contacts << " contacts, " << box.state.diagnostics.wall_contacts << " wall";
  State whole = box.state;
  initialize(box.model, whole);  // the list rebuilt, the forces once more: what each rank does below
  const auto at = index_by_id(whole.particles, whole.particles.size());
  double largest = 0;  // the largest force on a bead, the scale of round-off
  for (const Vec3& f : whole.particles.force) largest = std::max(largest, norm(f));
  for (unsigned ranks : {1u, 2u, 3u, 4u}) {
    SplitState split = split_state(box.model, box.state, ranks);
    initialize_ranks(box.model, split);
    std::size_t owned = 0, ghosts = 0;
    double worst_force = 0, worst_torque = 0;
    std::vector<BodyLoad> loads(box.model.bodies.size());
    for (const RankPart& part : split.ranks) {
      const ParticleStore& p = part.state.particles;
      owned += p.owned();
      ghosts += p.ghosts;
      for (std::size_t l = 0; l < p.owned(); ++l) {
        const std::size_t i = at.at(p.id[l]);
        worst_force = std::max(worst_force, norm(p.force[l] - whole.particles.force[i]));
        worst_torque = std::max(worst_torque, norm(p.torque[l] - whole.particles.torque[i]));
      }
      for (std::size_t k = 0; k < loads.size(); ++k) loads[k] += part.state.loads[k];
    }
    EXPECT_EQ(owned, whole.particles.size()) << ranks;
    if (ranks == 1) {
      EXPECT_EQ(ghosts, 0u);
      EXPECT_TRUE(test::same_bits(split.ranks[0].state.particles, whole.particles));
    } else {
      EXPECT_GT(ghosts, 100u) << ranks;
    }
    // A missing ghost or spring would be a whole contact force off (≳ 1e-6 of the largest).
    std::printf("%u ranks: worst force %.3g, torque %.3g of the largest force\n", ranks, worst_force / largest, worst_torque / largest);
    EXPECT_LE(worst_force, 1e-12 * largest) << ranks << " ranks";
    EXPECT_LE(worst_torque, 1e-12 * largest * 1e-3) << ranks << " ranks";
    for (std::size_t k = 0; k < loads.size(); ++k) {
      EXPECT_NEAR(loads[k].force.x, whole.loads[k].force.x, 1e-12 * largest) << ranks << " ranks, body " << k;
      EXPECT_NEAR(loads[k].force.z, whole.loads[k].force.z, 1e-12 * largest) << ranks << " ranks, body " << k;
      EXPECT_NEAR(loads[k].torque, whole.loads[k].torque, 1e-12 * largest * 0.02) << ranks << " ranks, body " << k;
    }
  }
}

TEST(SplitState, GatheringASplitGivesTheWholeBackBitForBit) {
  const test::PaddleBox& box = test::stirred_box();
  const SplitState split = split_state(box.model, box.state, 3);
  const State back = gather_state(split);
  const ParticleStore& a = box.state.particles;
  const ParticleStore& b = back.particles;
  ASSERT_EQ(b.size(), a.size());
  ASSERT_EQ(b.ghosts, 0u);
  const auto at = index_by_id(a, a.size());
  std::size_t wall_sets = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (k > 0) {
      ASSERT_LT(b.id[k - 1], b.id[k]);
    }
    const std::size_t i = at.at(b.id[k]);
    EXPECT_EQ(std::memcmp(&b.position[k], &a.position[i], sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(&b.velocity[k], &a.velocity[i], sizeof(Vec3)), 0);
    const WallSlots sa = a.wall_slots_of(i), sb = b.wall_slots_of(k);
    EXPECT_EQ(std::memcmp(&sa, &sb, sizeof(WallSlots)), 0);
    wall_sets += !sb.empty();
  }
  EXPECT_GT(wall_sets, 100u);
  // Every live spring, each pair once, from the same side.
  SpringCarry ca, cb;
  collect_springs(box.state.neighbors, ca);
  collect_springs(back.neighbors, cb);
  std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3> springs;
  for (std::size_t i = 0; i + 1 < ca.offsets.size(); ++i)
    for (std::uint32_t q = ca.offsets[i]; q < ca.offsets[i + 1]; ++q) {
      const std::uint32_t x = a.id[i], y = a.id[ca.partner[q]];
      springs[{std::min(x, y), std::max(x, y)}] = x < y ? ca.spring[q] : -1.0 * ca.spring[q];
    }
  ASSERT_GT(springs.size(), 1000u);
  std::size_t found = 0;
  for (std::size_t i = 0; i + 1 < cb.offsets.size(); ++i)
    for (std::uint32_t q = cb.offsets[i]; q < cb.offsets[i + 1]; ++q, ++found) {
      const std::uint32_t x = b.id[i], y = b.id[cb.partner[q]];
      const Vec3 s = x < y ? cb.spring[q] : -1.0 * cb.spring[q];
      const auto it = springs.find({std::min(x, y), std::max(x, y)});
      ASSERT_NE(it, springs.end());
      EXPECT_EQ(std::memcmp(&it->second, &s, sizeof(Vec3)), 0);
    }
  EXPECT_EQ(found, springs.size());
}

// Ranks in lockstep from the same state as one process: every step the same
// beads and mass, the beads migrating at the rebuilds, and the motion that of
// one process to round-off grown over a few hundred steps.
TEST(SplitState, RanksInLockstepFollowOneProcessAndNeverLoseABead) {
  const test::PaddleBox& box = test::stirred_box();
  double mass = 0;
  for (double im : box.state.particles.inv_mass) mass += 1 / im;
  constexpr unsigned kSteps = 400;
  State one = box.state;
  advance(box.model, one, kSteps);
  const auto at = index_by_id(one.particles, one.particles.size());
  for (unsigned ranks : {2u, 3u, 4u}) {
    SplitState split = split_state(box.model, box.state, ranks);
    for (RankPart& part : split.ranks) adopt(box.model, part.state);  // as after a drift: rebuilt in the first step
    std::size_t rebuilds = 0, migrated = 0;
    for (unsigned s = 0; s < kSteps; ++s) {
      const RankStepOutcome o = step_ranks(box.model, split);
      rebuilds += o.rebuilt;
      migrated += o.migrated;
      std::size_t count = 0;
      double m = 0;
      for (const RankPart& part : split.ranks) {
        count += part.state.particles.owned();
        for (std::size_t l = 0; l < part.state.particles.owned(); ++l) m += 1 / part.state.particles.inv_mass[l];
      }
      ASSERT_EQ(count, one.particles.size()) << ranks << " ranks, step " << s;
      ASSERT_NEAR(m, mass, 1e-12 * mass) << ranks << " ranks, step " << s;
    }
    EXPECT_GE(rebuilds, 2u) << ranks;
    EXPECT_GT(migrated, 0u) << ranks;
    double worst = 0, ke = 0;
    for (const RankPart& part : split.ranks) {
      const ParticleStore& p = part.state.particles;
      EXPECT_EQ(part.state.step, one.step);
      for (std::size_t l = 0; l < p.owned(); ++l)
        worst = std::max(worst, norm(p.position[l] - one.particles.position[at.at(p.id[l])]));
      ke += kinetic_energy(part.state);
    }
    std::printf("%u ranks: %zu rebuilds, %zu beads migrated, positions within %.3g m, kinetic energy %.3g off\n", ranks,
                rebuilds, migrated, worst, ke / kinetic_energy(one) - 1);
    EXPECT_LT(worst, 1e-12) << ranks << " ranks";  // m; the beads are 1.5 mm (a lost spring: ≳ 1e-7)
    EXPECT_NEAR(ke, kinetic_energy(one), 1e-10 * kinetic_energy(one)) << ranks << " ranks";
  }
}

// Each live pair's spring by its beads' ids (lower first), from the lower id's side.
using SpringsById = std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3>;
void add_springs(const State& s, SpringsById& out, std::size_t& twice) {
  SpringCarry scratch;
  std::vector<PairRecord> pairs;
  live_pairs(s, scratch, pairs);
  for (const PairRecord& q : pairs) {
    const bool lower = q.a < q.b;
    twice += !out.emplace(std::pair{std::min(q.a, q.b), std::max(q.a, q.b)}, lower ? q.spring : mirrored(q.spring))
                  .second;
  }
}

// A pair's history in one place (the rank that owns its keeper, which
// alone evaluates it): after a few hundred steps of migration, no pair is
// listed on two ranks, none of two ghosts, and the ranks' springs together
// are one process's, to round-off.
TEST(SplitState, EachPairsHistoryLivesOnOneRankAlone) {
  const test::PaddleBox& box = test::stirred_box();
  constexpr unsigned kSteps = 300;
  State one = box.state;
  advance(box.model, one, kSteps);
  SpringsById reference;
  std::size_t twice = 0;
  add_springs(one, reference, twice);
  ASSERT_GT(reference.size(), 500u);
  double largest = 0;
  for (const auto& [ids, s] : reference) largest = std::max(largest, norm(s));
  for (unsigned ranks : {2u, 3u, 4u}) {
    SplitState split = split_state(box.model, box.state, ranks);
    for (RankPart& part : split.ranks) adopt(box.model, part.state);
    std::size_t migrated = 0;
    for (unsigned s = 0; s < kSteps; ++s) migrated += step_ranks(box.model, split).migrated;
    EXPECT_GT(migrated, 0u) << ranks;
    SpringsById springs;
    twice = 0;
    std::size_t cross = 0, not_own = 0;
    for (const RankPart& part : split.ranks) {
      add_springs(part.state, springs, twice);
      const ParticleStore& p = part.state.particles;
      const NeighborList& list = part.state.neighbors;
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t k = 0; k < list.row_length[i]; ++k) {
          const std::uint32_t j = list.neighbors[list.slot(i, k)];
          if (j == i) continue;
          cross += j >= p.owned();
          // Listed here: two owned beads, or an owned one below its ghost partner's id.
          not_own += !(i < p.owned() && (j < p.owned() || pair_keeper(p.id[i], p.id[j]) == p.id[i]));
        }
    }
    EXPECT_EQ(twice, 0u) << ranks << " ranks: pairs whose spring is on two ranks";
    EXPECT_EQ(not_own, 0u) << ranks << " ranks";
    EXPECT_GT(cross, 50u) << ranks << " ranks: pairs listed across a cut";
    EXPECT_EQ(springs.size(), reference.size()) << ranks;
    double worst = 0;
    std::size_t missing = 0;
    for (const auto& [ids, s] : reference) {
      const auto it = springs.find(ids);
      if (it == springs.end()) {
        ++missing;
        continue;
      }
      worst = std::max(worst, norm(it->second - s));
    }
    std::printf("%u ranks: %zu springs (%zu pairs listed across cuts), worst %.3g of the largest\n", ranks,
                springs.size(), cross, worst / largest);
    EXPECT_EQ(missing, 0u) << ranks;
    EXPECT_LE(worst, 1e-9 * largest) << ranks;
  }
}

// Two ranks cut at x = 10 mm: a bead sliding, then rolling, on the floor of a
// box, bouncing off its ends, crosses the cut again and again; its wall
// springs migrate with it, and having no pair, its motion is that of one
// process bit for bit. A second bead rests on the other rank's side.
TEST(SplitState, ABeadRollingAcrossTheCutManyTimesKeepsItsWallSpringsBitForBit) {
  Material mat = test::table1_material();
  const Vec3 lo{0, 0, 0}, hi{0.02, 0.01, 0.01};
  Model model = test::model_with(mat, lo, hi);
  model.gravity = {0, 0, -9.81};
  test::add_box(model, lo, hi, 0.9, 0.3);
  const double R = 0.5 * mat.diameter;
  State whole;
  add_particle(whole.particles, model.materials, 0, {0.004, 0.0025, R}, {0.6, 0.02, 0}, {0, 0, 0});
  add_particle(whole.particles, model.materials, 0, {0.016, 0.0075, R}, {});
  initialize(model, whole);
  Decomposition cut;
  cut.domain = {lo, hi};
  cut.nodes = {{0, 0.01, 1, 2, -1}, {0, 0, -1, -1, 0}, {0, 0, -1, -1, 1}};
  cut.boxes = {{lo, {0.01, hi.y, hi.z}}, {{0.01, lo.y, lo.z}, hi}};
  SplitState split = split_state(model, whole, cut);
  for (RankPart& part : split.ranks) adopt(model, part.state);
  State one = whole;
  std::size_t migrated = 0, checks = 0, rebuilt_ranks = 0;
  int side = 0;  // the rolling bead's side of the cut, and how often it changed
  unsigned crossings = 0;
  for (unsigned s = 1; s <= 30000; ++s) {
    step(model, one);
    const RankStepOutcome o = step_ranks(model, split, {INFINITY});  // the cut kept
    migrated += o.migrated;
    rebuilt_ranks += o.rebuilt;
    const std::size_t a = one.particles.id[0] == 0 ? 0 : 1;
    const int now = one.particles.position[a].x < 0.01 ? 0 : 1;
    crossings += now != side;
    side = now;
    if (s % 500 != 0) continue;
    for (const RankPart& part : split.ranks)
      for (std::size_t l = 0; l < part.state.particles.owned(); ++l) {
        const ParticleStore& p = part.state.particles;
        const std::size_t i = one.particles.id[0] == p.id[l] ? 0 : 1;
        ASSERT_EQ(std::memcmp(&p.position[l], &one.particles.position[i], sizeof(Vec3)), 0) << "step " << s;
        ASSERT_EQ(std::memcmp(&p.velocity[l], &one.particles.velocity[i], sizeof(Vec3)), 0) << "step " << s;
        ASSERT_EQ(std::memcmp(&p.angular_velocity[l], &one.particles.angular_velocity[i], sizeof(Vec3)), 0)
            << "step " << s;
        ++checks;
      }
  }
  std::printf("the rolling bead crossed the cut %u times, %zu migrations, %zu rebuilds (one process %llu)\n", crossings, migrated, rebuilt_ranks, (unsigned long long)one.rebuilds);
  EXPECT_GE(crossings, 4u);
  EXPECT_GE(migrated, 4u);
  EXPECT_EQ(checks, 120u);
  // The friction of the floor spun it up (the last bounce set it sliding again).
  const std::size_t a = one.particles.id[0] == 0 ? 0 : 1;
  EXPECT_GT(std::fabs(one.particles.angular_velocity[a].y) * R, 0.5 * std::fabs(one.particles.velocity[a].x));
}

}  // namespace
}  // namespace blendem
