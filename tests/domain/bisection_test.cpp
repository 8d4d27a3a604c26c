// Recursive coordinate bisection (domain/bisection.hpp): the boxes tile the
// domain, each bead's owner's box holds it, the counts are balanced however
// unevenly the beads fill the domain, ties on a lattice are never parted, and
// each rank's ghosts are exactly the others' beads within the halo of its box.
#include "blendem/domain/bisection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace blendem {
namespace {

bool inside(const Box& b, Vec3 r) {
  return b.lo.x <= r.x && r.x < b.hi.x && b.lo.y <= r.y && r.y < b.hi.y && b.lo.z <= r.z && r.z < b.hi.z;
}

// Beads in the bottom fifth of a trough 0.3 × 0.2 × 0.1 m, as a mixer's bed lies.
std::vector<Vec3> bed_in_the_bottom(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> x(n);
  for (Vec3& r : x) r = {0.3 * u(rng), 0.04 * u(rng) * u(rng), 0.1 * u(rng)};
  return x;
}

const Box kDomain{{0, 0, 0}, {0.3, 0.2, 0.1}};

std::vector<std::size_t> counts_of(const Decomposition& d, const std::vector<Vec3>& x) {
  std::vector<std::size_t> counts(d.ranks(), 0);
  for (const Vec3& r : x) ++counts[owner_of(d, r)];
  return counts;
}

TEST(Bisection, EachRankHoldsItsShareOfAnUnevenBed) {
  const std::vector<Vec3> x = bed_in_the_bottom(10007, 1);
  for (unsigned ranks = 1; ranks <= 13; ++ranks) {
    const Decomposition d = bisect(x, kDomain, ranks);
    ASSERT_EQ(d.ranks(), ranks);
    const std::vector<std::size_t> counts = counts_of(d, x);
    // Distinct coordinates: each cut is exact to a bead, so a rank is off its share by a bead a level at most.
    const double share = static_cast<double>(x.size()) / ranks;
    for (unsigned k = 0; k < ranks; ++k) EXPECT_NEAR(static_cast<double>(counts[k]), share, 5.0) << ranks << " ranks";
    EXPECT_LT(imbalance(counts), 1.002) << ranks << " ranks";
    for (const Vec3& r : x) EXPECT_TRUE(inside(d.boxes[owner_of(d, r)], r));
  }
  // Equal volumes would have given most of 8 ranks nothing: the bed fills a fifth of the height.
  const Decomposition eight = bisect(x, kDomain, 8);
  for (const Box& b : eight.boxes) EXPECT_LT(b.hi.y - b.lo.y, 0.2);
}

TEST(Bisection, TheBoxesTileTheDomain) {
  const std::vector<Vec3> x = bed_in_the_bottom(5000, 2);
  const Decomposition d = bisect(x, kDomain, 7);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  double volume = 0;
  for (const Box& b : d.boxes) volume += (b.hi.x - b.lo.x) * (b.hi.y - b.lo.y) * (b.hi.z - b.lo.z);
  EXPECT_NEAR(volume, 0.3 * 0.2 * 0.1, 1e-15);
  for (int s = 0; s < 20000; ++s) {
    const Vec3 r{0.3 * u(rng), 0.2 * u(rng), 0.1 * u(rng)};
    int holders = 0;
    for (const Box& b : d.boxes) holders += inside(b, r);
    EXPECT_EQ(holders, 1);
    EXPECT_TRUE(inside(d.boxes[owner_of(d, r)], r));
  }
}

// A simple cubic lattice: whole planes of beads share a coordinate, which a
// cut cannot part; every rank still gets beads, balanced as the planes allow.
TEST(Bisection, LatticePlanesAreNeverParted) {
  std::vector<Vec3> x;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 5; ++k) x.push_back({0.01 + 0.02 * i, 0.01 + 0.002 * j, 0.01 + 0.015 * k});
  for (unsigned ranks : {2u, 3u, 4u, 6u, 8u}) {
    const Decomposition d = bisect(x, kDomain, ranks);
    // Each cut lies on a plane of the lattice (its beads go up with it).
    for (const Decomposition::Node& n : d.nodes) {
      if (n.rank >= 0) continue;
      EXPECT_TRUE(std::any_of(x.begin(), x.end(),
                              [&](Vec3 r) { return (n.axis == 0 ? r.x : n.axis == 1 ? r.y : r.z) == n.cut; }));
    }
    const std::vector<std::size_t> counts = counts_of(d, x);
    for (std::size_t c : counts) EXPECT_GT(c, 0u) << ranks << " ranks";
    EXPECT_LT(imbalance(counts), 1.5) << ranks << " ranks";
  }
}

TEST(Bisection, GhostsAreTheOthersBeadsWithinTheHalo) {
  const std::vector<Vec3> x = bed_in_the_bottom(3000, 4);
  const Decomposition d = bisect(x, kDomain, 5);
  std::vector<std::uint32_t> owner(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) owner[i] = owner_of(d, x[i]);
  const double halo = 0.004;
  const std::vector<std::vector<std::uint32_t>> ghosts = ghosts_of(d, x, owner, halo);
  std::size_t total = 0;
  for (unsigned k = 0; k < d.ranks(); ++k) {
    std::vector<char> is_ghost(x.size(), 0);
    for (std::uint32_t i : ghosts[k]) is_ghost[i] = 1;
    total += ghosts[k].size();
    for (std::size_t i = 0; i < x.size(); ++i) {
      // Brute force: the nearest point of the box.
      const Box& b = d.boxes[k];
      const Vec3 near{std::clamp(x[i].x, b.lo.x, b.hi.x), std::clamp(x[i].y, b.lo.y, b.hi.y),
                      std::clamp(x[i].z, b.lo.z, b.hi.z)};
      const bool expected = owner[i] != k && norm(x[i] - near) <= halo;
      EXPECT_EQ(is_ghost[i] != 0, expected) << "bead " << i << " rank " << k;
    }
  }
  EXPECT_GT(total, 100u);  // the halo is crossed
}

TEST(Bisection, NoRankOrMoreRanksThanBeadsAreRefused) {
  const std::vector<Vec3> x = bed_in_the_bottom(4, 5);
  EXPECT_THROW(bisect(x, kDomain, 0), std::invalid_argument);
  EXPECT_THROW(bisect(x, kDomain, 5), std::invalid_argument);
  EXPECT_NO_THROW(bisect(x, kDomain, 4));
  // Four beads at one point cannot be cut at all.
  const std::vector<Vec3> same(4, Vec3{0.1, 0.01, 0.05});
  EXPECT_THROW(bisect(same, kDomain, 2), std::invalid_argument);
}

}  // namespace
}  // namespace blendem
