// A re-sort moves every particle array alike (ParticleStore::apply_permutation,
// which moves the values cycle by cycle in place): new index i holds what old
// index order[i] held, for permutations with long cycles, fixed points and
// two-cycles, checked against a copy permuted the plain way.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include "blendem/particles/particle_store.hpp"

namespace blendem {
namespace {

ParticleStore numbered(std::size_t n) {
  ParticleStore p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i);
    p.id[i] = 1000 + i;
    p.type[i] = static_cast<std::uint16_t>(i % 3);
    p.radius[i] = 1e-3 + x;
    p.inv_mass[i] = 2 + x, p.inv_inertia[i] = 3 + x;
    p.position[i] = {x, -x, 0.5 * x};
    p.velocity[i] = {x + 1, x + 2, x + 3};
    p.angular_velocity[i] = {-x, 2 * x, 3 * x};
    p.force[i] = {7 * x, 8 * x, 9 * x};
    p.torque[i] = {x - 1, x - 2, x - 3};
    p.wall_set[i] = i % 4 == 0 ? kNoWallSet : static_cast<std::uint32_t>(i);
  }
  return p;
}

void expect_permuted(const std::vector<std::uint32_t>& order) {
  const ParticleStore before = numbered(order.size());
  ParticleStore p = numbered(order.size());
  p.apply_permutation(order);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t o = order[i];
    ASSERT_EQ(p.id[i], before.id[o]) << "new index " << i;
    EXPECT_EQ(p.type[i], before.type[o]);
    EXPECT_EQ(p.radius[i], before.radius[o]);
    EXPECT_EQ(p.inv_mass[i], before.inv_mass[o]);
    EXPECT_EQ(p.inv_inertia[i], before.inv_inertia[o]);
    EXPECT_EQ(p.position[i], before.position[o]);
    EXPECT_EQ(p.velocity[i], before.velocity[o]);
    EXPECT_EQ(p.angular_velocity[i], before.angular_velocity[o]);
    EXPECT_EQ(p.force[i], before.force[o]);
    EXPECT_EQ(p.torque[i], before.torque[o]);
    EXPECT_EQ(p.wall_set[i], before.wall_set[o]);
  }
}

TEST(ParticleStore, PermutationWithFixedPointsAndShortCycles) {
  // 0 and 5 stay; (1 2) swap; 3 → 4 → 6 → 3.
  expect_permuted({0, 2, 1, 6, 3, 5, 4});
}

TEST(ParticleStore, RandomPermutationOfTenThousand) {
  std::vector<std::uint32_t> order(10000);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  expect_permuted(order);
}

TEST(ParticleStore, IdentityAndEmptyPermutations) {
  std::vector<std::uint32_t> identity(50);
  std::iota(identity.begin(), identity.end(), 0u);
  expect_permuted(identity);
  expect_permuted({});
}

// A repeated index or one past the end would send the cycle walk round forever.
TEST(ParticleStore, AnOrderThatIsNoPermutationIsRefused) {
  ParticleStore p = numbered(4);
  EXPECT_THROW(p.apply_permutation(std::vector<std::uint32_t>{1, 1, 2, 3}), std::invalid_argument);
  p = numbered(4);
  EXPECT_THROW(p.apply_permutation(std::vector<std::uint32_t>{1, 2, 3, 4}), std::invalid_argument);
  p = numbered(4);
  EXPECT_THROW(p.apply_permutation(std::vector<std::uint32_t>{0, 1, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace blendem
