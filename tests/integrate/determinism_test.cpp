// The same case twice, and on 1 and 2 threads, gives bitwise identical states:
// every particle's contacts are summed in an order fixed by the list (its own
// row, then the reactions phase by phase) and every reduction runs over fixed
// blocks.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "blendem/fill/lattice.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

ParticleStore run(int threads) {
  omp_set_num_threads(threads);
  Material mat = test::table1_material();
  const Vec3 lo{0, 0, 0}, hi{0.02, 0.04, 0.02};
  Model model = test::model_with(mat, lo, hi);
  test::add_box(model, lo, hi, 0.9, 0.3);
  const unsigned paddle = add_body(model, "paddle", {capsule({0.01, 0.004, 0.002}, {0.01, 0.004, 0.018}, 0.002)},
                                   lo, hi);
  model.bodies[paddle].motion = {true, {0.01, 0.01, 0.01}, {0, 0, 1}, 20.0, 0.01, 0};
  model.build_contact_laws();
  State state;
  LatticeSpec lattice{{0.001, 0.008, 0.001}, {0.019, 0.039, 0.019}, 1.7e-3, 0.1e-3, 5000, 9};
  add_particles(state.particles, model.materials, 0, lattice_positions(lattice));
  initialize(model, state);
  for (int s = 0; s < 3000; ++s) step(model, state);
  EXPECT_GT(state.rebuilds, 3u);
  return state.particles;
}

bool bitwise_equal(const ParticleStore& a, const ParticleStore& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  return same(a.id, b.id) && same(a.position, b.position) && same(a.velocity, b.velocity) &&
         same(a.angular_velocity, b.angular_velocity) && same(a.force, b.force) && same(a.torque, b.torque);
}

TEST(Determinism, SameCaseTwiceAndOnOneAndTwoThreadsIsBitwiseIdentical) {
  const int saved = omp_get_max_threads();
  const ParticleStore one = run(1);
  const ParticleStore two = run(2);
  const ParticleStore two_again = run(2);
  omp_set_num_threads(saved);
  EXPECT_TRUE(bitwise_equal(two, two_again));
  EXPECT_TRUE(bitwise_equal(one, two));
}

}  // namespace
}  // namespace blendem
