// 10 000 beads settle in a box: at rest the walls carry the whole weight.
#include <gtest/gtest.h>

#include "blendem/fill/lattice.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

TEST(SettledBed, WallsCarryTheWeightAndBeadsComeToRest) {
  Material mat = test::table1_material();
  // A lower restitution than Table 1 only makes the bed come to rest sooner;
  // the statics checked here do not depend on it.
  mat.restitution = 0.3;
  const Vec3 lo{0, 0, 0}, hi{0.03, 0.08, 0.03};
  Model model = test::model_with(mat, lo, hi);
  test::add_box(model, lo, hi, 0.3, 0.3);
  State state;
  LatticeSpec lattice{{0.0009, 0.0009, 0.0009}, {0.0291, 0.079, 0.0291}, 1.65e-3, 0.07e-3, 10000, 11};
  add_particles(state.particles, model.materials, 0, lattice_positions(lattice));
  ASSERT_EQ(state.particles.size(), 10000u);
  initialize(model, state);
  double max_speed = 1;
  while (state.time < 1.5 && !(state.time > 0.2 && max_speed < 1e-3)) {
    step(model, state);
    max_speed = state.diagnostics.max_speed;
  }
  std::printf("settled after %.3f s\n", state.time);
  EXPECT_LT(max_speed, 1e-3);
  const double weight = 10000 * mat.mass() * 9.81;
  EXPECT_NEAR(-state.loads[0].force.y, weight, 0.005 * weight);
  EXPECT_LT(std::fabs(state.loads[0].force.x), 0.005 * weight);
  EXPECT_LT(std::fabs(state.loads[0].force.z), 0.005 * weight);
}

}  // namespace
}  // namespace blendem
