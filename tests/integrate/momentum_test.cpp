// Momentum in particle–particle contacts. An oblique, frictional collision of
// two beads of unequal size and density keeps the total linear momentum to
// round-off. The total angular momentum (orbital + spin) is not a constant of
// SPEC §2's law: its torque arm is R (T = (−R·n) × F_T), so the two arms add
// to R_i + R_j = |x_i − x_j| + δ and each contact turns the pair by
// dL/dt = −δ·(n × F_T). The test holds L to exactly that, to round-off, so
// that a torque of the wrong sign, arm or partner shows; and a stirred
// cluster of two materials keeps its linear momentum over many steps.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "support/scenario.hpp"

namespace blendem {
namespace {

Model two_materials() {
  Material a = test::table1_material(), b = test::table1_material();
  a.diameter = 2.0e-3;
  b.diameter = 1.2e-3, b.density = 7800, b.stiffness = 2000, b.restitution = 0.7, b.friction = 0.5;
  Model model = test::model_with(a, {-0.02, -0.02, -0.02}, {0.02, 0.02, 0.02});
  model.materials.materials.push_back(b);
  model.gravity = {0, 0, 0};
  model.build_contact_laws();
  return model;
}

Vec3 linear_momentum(const ParticleStore& p) {
  Vec3 sum;
  for (std::size_t i = 0; i < p.size(); ++i) sum += (1 / p.inv_mass[i]) * p.velocity[i];
  return sum;
}

Vec3 angular_momentum(const ParticleStore& p) {
  Vec3 sum;
  for (std::size_t i = 0; i < p.size(); ++i)
    sum += cross(p.position[i], (1 / p.inv_mass[i]) * p.velocity[i]) + (1 / p.inv_inertia[i]) * p.angular_velocity[i];
  return sum;
}

// −δ·(n × F_T) of the pair's contact at the state's positions and forces
// (zero when apart); n from bead 1 towards bead 0, F_T the tangential part of
// the force on bead 0.
Vec3 arm_defect(const State& s) {
  const ParticleStore& p = s.particles;
  const std::size_t i = p.id[0] == 0 ? 0 : 1, j = 1 - i;
  const Vec3 d = p.position[i] - p.position[j];
  const double dist = norm(d), overlap = p.radius[i] + p.radius[j] - dist;
  if (overlap <= 0) return {};
  const Vec3 n = (1 / dist) * d;
  const Vec3 ft = p.force[i] - dot(p.force[i], n) * n;
  return -overlap * cross(n, ft);
}

TEST(Momentum, AnObliqueFrictionalCollisionOfUnequalBeadsKeepsItsMomentumToRoundOff) {
  for (const Vec3 spin : {Vec3{0, 0, 0}, Vec3{0, 0, 400}, Vec3{-300, 200, 900}}) {
    const Model model = two_materials();
    State state;
    // Bead 0 (2 mm, 2500 kg/m³) at the origin; bead 1 (1.2 mm, 7800 kg/m³)
    // off its path by half the reach, coming in at 0.5 m/s: an oblique hit
    // whose tangential force slides (μ = 0.4 of the pair) or sticks with the spins.
    add_particle(state.particles, model.materials, 0, {0, 0, 0}, {0.1, 0, 0}, spin);
    add_particle(state.particles, model.materials, 1, {2.2e-3, 0.8e-3, 0.1e-3}, {-0.4, 0, 0.05}, -0.5 * spin);
    initialize(model, state);
    const Vec3 p0 = linear_momentum(state.particles), l0 = angular_momentum(state.particles);
    const double p_scale = 0.1 / state.particles.inv_mass[0] + 0.4 / state.particles.inv_mass[1];
    const double dt = model.time_step;
    Vec3 predicted = 0.5 * dt * arm_defect(state);  // the first evaluation serves one half kick
    double largest_defect = 0;
    bool touched = false;
    for (int k = 0; k < 2000; ++k) {
      step(model, state);
      const Vec3 d = arm_defect(state);
      touched = touched || norm(d) > 0;
      largest_defect = std::max(largest_defect, norm(d));
      predicted += dt * d;  // this evaluation serves this step's closing and the next opening half kick
      const Vec3 p = linear_momentum(state.particles);
      ASSERT_LT(norm(p - p0), 1e-14 * p_scale) << "step " << k;
    }
    predicted -= 0.5 * dt * arm_defect(state);  // the last one served only its closing half kick
    ASSERT_TRUE(touched);
    EXPECT_EQ(state.diagnostics.contacts, 0u) << "the beads should have parted";
    const Vec3 l = angular_momentum(state.particles);
    const double scale = norm(l0) + norm(cross(state.particles.position[1], state.particles.velocity[1])) /
                                        state.particles.inv_mass[1];
    // The bookkeeping holds to round-off; the defect itself is far above it.
    EXPECT_LT(norm(l - l0 - predicted), 1e-11 * scale) << "spin " << spin.z;
    EXPECT_GT(norm(predicted), 1e-5 * scale) << "spin " << spin.z;
    std::printf("spin (%g, %g, %g): |ΔL| %.3e, predicted by the arms %.3e, residual %.1e (scale %.3e)\n", spin.x,
                spin.y, spin.z, norm(l - l0), norm(predicted), norm(l - l0 - predicted), scale);
  }
}

TEST(Momentum, AStirredClusterOfTwoMaterialsKeepsItsLinearMomentumOnOneAndTwoThreads) {
  const Model model = two_materials();
  State start;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  // A 7³ lattice of 1.58 mm, the two materials in a checkerboard: each 2 mm
  // bead touches its 1.2 mm neighbours (reach 1.6 mm), and all move at up to
  // 0.3 m/s with spins of up to 500 rad/s, so that contacts open and close.
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 7; ++i)
        add_particle(start.particles, model.materials, (i + j + k) % 2,
                     {1.58e-3 * (i - 3), 1.58e-3 * (j - 3), 1.58e-3 * (k - 3)},
                     {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)}, {500 * u(rng), 500 * u(rng), 500 * u(rng)});
  const Vec3 p0 = linear_momentum(start.particles);
  double scale = 0;
  for (std::size_t i = 0; i < start.particles.size(); ++i)
    scale += norm(start.particles.velocity[i]) / start.particles.inv_mass[i];
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    State state = start;
    initialize(model, state);
    EXPECT_GT(state.diagnostics.contacts, 300u) << "the lattice's neighbours should touch";
    std::uint64_t contacts_seen = 0;
    for (int k = 0; k < 50; ++k) {
      advance(model, state, 10);
      contacts_seen += state.diagnostics.contacts;
      EXPECT_LT(norm(linear_momentum(state.particles) - p0), 1e-13 * scale) << threads << " threads, step " << 10 * k;
    }
    EXPECT_GT(contacts_seen, 1000u) << "the beads should collide as the cluster flies apart";
  }
  omp_set_num_threads(saved);
}

}  // namespace
}  // namespace blendem
