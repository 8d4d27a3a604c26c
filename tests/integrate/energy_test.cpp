// With e = 1 and μ = 0 the contacts are ideal springs: the total energy
// (kinetic + gravitational + elastic) of a gas of beads in a closed box must
// stay constant; velocity Verlet keeps it bounded.
#include <gtest/gtest.h>

#include <random>

#include "blendem/fill/lattice.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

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
    for (const Shape& s : model.shapes) {
      const double overlap = p.radius[i] - sample_shape(s, nullptr, p.position[i]).distance;
      if (overlap > 0) energy += 0.5 * k * overlap * overlap;
    }
  }
  return energy;
}

TEST(Energy, ElasticFrictionlessGasKeepsTotalEnergy) {
  Material mat = test::table1_material();
  mat.restitution = 1;
  mat.friction = 0;
  const Vec3 lo{0, 0, 0}, hi{0.03, 0.03, 0.03};
  Model model = test::model_with(mat, lo, hi);
  test::add_box(model, lo, hi, 1.0, 0.0);
  State state;
  LatticeSpec lattice{{0.002, 0.002, 0.002}, {0.028, 0.028, 0.028}, 2.6e-3, 0.2e-3, 1000, 7};
  add_particles(state.particles, model.materials, 0, lattice_positions(lattice));
  ASSERT_EQ(state.particles.size(), 1000u);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> speed(0, 0.3);
  for (Vec3& v : state.particles.velocity) v = {speed(rng), speed(rng), speed(rng)};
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

}  // namespace
}  // namespace blendem
