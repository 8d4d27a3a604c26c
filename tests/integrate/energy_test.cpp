// With e = 1 and μ = 0 the contacts are ideal springs: the total energy
// (kinetic + gravitational + elastic) of a gas of beads in a closed box must
// stay constant; velocity Verlet keeps it bounded.
#include <gtest/gtest.h>

#include <random>

#include "blendem/fill/lattice.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

// Kinetic + gravitational + elastic energy; the walls' overlaps at each
// body's pose of the state's time.
double total_energy(const Model& model, const State& state) {
  const ParticleStore& p = state.particles;
  const double k = model.materials.materials[0].stiffness;
  double energy = kinetic_energy(state);
  for (std::size_t i = 0; i < p.size(); ++i) {
    energy -= dot(model.gravity, p.position[i]) / p.inv_mass[i];
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double overlap = p.radius[i] + p.radius[j] - norm(p.position[i] - p.position[j]);
      if (overlap > 0) energy += 0.5 * k * overlap * overlap;
    }
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const Body& body = model.bodies[b];
      const Vec3 r = to_body_frame(body_pose(body, state.time), body.motion.enabled, p.position[i]);
      for (unsigned s = body.first_shape; s < body.first_shape + body.shape_count; ++s) {
        const double overlap = p.radius[i] - sample_shape(model.shapes[s], nullptr, r).distance;
        if (overlap > 0) energy += 0.5 * k * overlap * overlap;
      }
    }
  }
  return energy;
}

// Ideal springs (e = 1, μ = 0) in a closed box of 30 mm, its walls alike.
Model elastic_frictionless_box() {
  Material mat = test::table1_material();
  mat.restitution = 1;
  mat.friction = 0;
  const Vec3 lo{0, 0, 0}, hi{0.03, 0.03, 0.03};
  Model model = test::model_with(mat, lo, hi);
  test::add_box(model, lo, hi, 1.0, 0.0);
  return model;
}

// Gas speeds: each velocity component normal with deviation `sigma` (m/s).
void give_random_velocities(State& state, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> speed(0, sigma);
  for (Vec3& v : state.particles.velocity) v = {speed(rng), speed(rng), speed(rng)};
}

TEST(Energy, ElasticFrictionlessGasKeepsTotalEnergy) {
  Model model = elastic_frictionless_box();
  State state;
  LatticeSpec lattice{{0.002, 0.002, 0.002}, {0.028, 0.028, 0.028}, 2.6e-3, 0.2e-3, 1000, 7};
  add_particles(state.particles, model.materials, 0, lattice_positions(lattice));
  ASSERT_EQ(state.particles.size(), 1000u);
  give_random_velocities(state, 0.3, 3);
  // The force switches on with a kink at first touch, so velocity Verlet's
  // energy error grows with Δt at each collision; a quarter of Table 1's Δt
  // keeps the drift of 10⁵ steps well inside 0.1%.
  model.time_step = 2.5e-6;
  initialize(model, state);
  const double e0 = total_energy(model, state);
  double worst = 0;
  for (int s = 1; s <= 100000; ++s) {
    step(model, state);
    if (s % 10000 == 0) worst = std::max(worst, std::fabs(total_energy(model, state) - e0) / e0);
  }
  EXPECT_LT(worst, 1e-3);
  std::printf("relative energy drift over 1e5 steps: %.3g\n", worst);
  EXPECT_GT(state.rebuilds, 10u);  // the list was rebuilt and re-sorted on the way
}

// A turning paddle stirs the same kind of gas: the beads' energy grows by the
// work the paddle does on them, ∫ P dt (P = F · v_wall summed over its
// contacts, the body's load), within 1% of that work.
TEST(Energy, APaddleStirringAnElasticGasAddsTheWorkItDoes) {
  Model model = elastic_frictionless_box();
  model.gravity = {0, 0, 0};
  const Vec3 lo = model.domain_min, hi = model.domain_max;
  // A rod of 4 mm through the box's middle, turning about z at 40 rad/s
  // (its tips at 0.4 m/s), from rest over 10 ms.
  const unsigned paddle =
      add_body(model, "paddle", {capsule({0.005, 0.015, 0.015}, {0.025, 0.015, 0.015}, 0.002)}, lo, hi);
  model.bodies[paddle].motion = {true, {0.015, 0.015, 0.015}, {0, 0, 1}, 40.0, 0.01, 0};
  model.bodies[paddle].restitution = 1;
  model.bodies[paddle].friction = 0;
  model.build_contact_laws();
  State state;
  LatticeSpec lattice{{0.002, 0.002, 0.002}, {0.028, 0.028, 0.028}, 2.6e-3, 0.2e-3, 500, 11};
  std::vector<Vec3> sites = lattice_positions(lattice);
  std::erase_if(sites, [](Vec3 r) {  // clear of the rod's sweep
    return std::fabs(r.z - 0.015) < 0.0035 && std::hypot(r.x - 0.015, r.y - 0.015) < 0.0115;
  });
  add_particles(state.particles, model.materials, 0, sites);
  give_random_velocities(state, 0.1, 4);
  model.time_step = 2.5e-6;
  initialize(model, state);
  const double e0 = total_energy(model, state);
  double work = 0, power_before = state.loads[paddle].power;
  for (int s = 1; s <= 20000; ++s) {
    step(model, state);
    work += 0.5 * model.time_step * (power_before + state.loads[paddle].power);  // trapezoid over the step
    power_before = state.loads[paddle].power;
  }
  const double gain = total_energy(model, state) - e0;
  std::printf("energy %.4g J, gained %.4g J, the paddle's work %.4g J: %.3f%% apart\n", e0, gain, work,
              100 * std::fabs(gain - work) / work);
  EXPECT_GT(work, 0.05 * e0) << "the paddle should do work that matters against the gas's energy";
  EXPECT_NEAR(gain, work, 0.01 * work);
  EXPECT_GT(state.rebuilds, 3u);
}

}  // namespace
}  // namespace blendem
