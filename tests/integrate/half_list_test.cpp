// The half list across many blocks: a flat slab of dense gas whose pairs
// join rows of different blocks of the step, so that the pair phase runs in
// several phases. Its forces must equal an O(N²) sum of
// every pair from each side, and its runs on 1, 2 and 3 threads must agree
// bit for bit (the sums into a particle come in an order fixed by the list).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <random>

#include "blendem/core/reduce.hpp"
#include "blendem/integrate/contact_kernels.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

struct Slab {
  Model model;
  State state;
};

// Two layers of 68 × 68 beads, 1.45 mm apart (overlaps of a few per cent of
// d, jittered), in a box of 100 × 100 × 3 mm (two planes of cells).
Slab dense_slab() {
  Material mat = test::table1_material();
  Slab s;
  const Vec3 lo{0, 0, 0}, hi{0.1, 0.1, 0.003};
  s.model = test::model_with(mat, lo, {0.1, 0.1, 0.0035});  // two planes of cells (1.65 mm)
  test::add_box(s.model, lo, hi, 0.9, 0.3);  // keeps the two layers within reach of each other
  s.model.build_contact_laws();
  s.model.gravity = {0, 0, 0};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.03e-3, 0.03e-3), vel(-0.5, 0.5), spin(-300, 300);
  std::vector<Vec3> x;
  for (double z : {0.8e-3, 2.2e-3})
    for (int iy = 0; iy < 68; ++iy)
      for (int ix = 0; ix < 68; ++ix)
        x.push_back({1e-3 + 1.45e-3 * ix + jitter(rng), 1e-3 + 1.45e-3 * iy + jitter(rng), z + jitter(rng)});
  add_particles(s.state.particles, s.model.materials, 0, x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    s.state.particles.velocity[i] = {vel(rng), vel(rng), vel(rng)};
    s.state.particles.angular_velocity[i] = {spin(rng), spin(rng), spin(rng)};
  }
  return s;
}

TEST(HalfList, ForcesAcrossManyBlocksEqualEveryPairFromBothSides) {
  Slab s = dense_slab();
  initialize(s.model, s.state);
  const ParticleStore& p = s.state.particles;
  ASSERT_GE(s.state.neighbors.phase_count(), 3u) << "the case must spread partners over blocks";
  ASSERT_GT(p.size(), 3 * kReduceBlock);
  ASSERT_GT(s.state.diagnostics.contacts, 2000u);
  const ContactLaw& law = s.model.materials.pair(0, 0);
  const double R = p.radius[0];
  std::vector<Vec3> f(p.size()), t(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j) {
      const Vec3 d = p.position[i] - p.position[j];
      const double dist = norm(d);
      if (i == j || dist >= 2 * R) continue;
      const Vec3 n = (1.0 / dist) * d;
      const ContactGeometry g{n, 2 * R - dist,
                              (p.velocity[i] + cross(p.angular_velocity[i], -R * n)) -
                                  (p.velocity[j] + cross(p.angular_velocity[j], R * n)),
                              damping_coefficient(law, 1.0 / (2 * p.inv_mass[0]))};
      Vec3 spring{};  // fresh contacts
      const ContactForce c = evaluate_contact(law, g, s.model.time_step, spring);
      f[i] += c.force;
      t[i] += cross(-R * n, c.tangential);
    }
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(norm(p.force[i] - f[i]), 0, 1e-12 * (1 + norm(f[i]))) << i;
    EXPECT_NEAR(norm(p.torque[i] - t[i]), 0, 1e-15 * (1 + norm(t[i]))) << i;
  }
}

ParticleStore run_slab(int threads) {
  omp_set_num_threads(threads);
  Slab s = dense_slab();
  initialize(s.model, s.state);
  for (int k = 0; k < 60; ++k) step(s.model, s.state);
  EXPECT_GT(s.state.rebuilds, 5u);
  EXPECT_GE(s.state.neighbors.phase_count(), 3u);
  return s.state.particles;
}

bool same(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

TEST(HalfList, ManyBlocksOnOneTwoAndThreeThreadsAreBitwiseIdentical) {
  const int saved = omp_get_max_threads();
  const ParticleStore one = run_slab(1), two = run_slab(2), three = run_slab(3);
  omp_set_num_threads(saved);
  for (const ParticleStore* other : {&two, &three}) {
    EXPECT_TRUE(same(one.position, other->position));
    EXPECT_TRUE(same(one.velocity, other->velocity));
    EXPECT_TRUE(same(one.angular_velocity, other->angular_velocity));
    EXPECT_TRUE(same(one.force, other->force));
    EXPECT_TRUE(same(one.torque, other->torque));
  }
}

}  // namespace
}  // namespace blendem
