// A sphere launched sliding on a plane: friction slows it and spins it up until
// it rolls, at t = 2v₀/(7μg) with speed 5v₀/7 (solid sphere, Coulomb friction).
#include <gtest/gtest.h>

#include "support/scenario.hpp"

namespace blendem {
namespace {

TEST(Rolling, SlidingSphereStartsToRollAtAnalyticTimeAndSpeed) {
  Material mat = test::table1_material();
  Model model = test::model_with(mat, {-0.1, -0.01, -0.01}, {0.1, 0.01, 0.01});
  add_body(model, "floor", {half_space({0, 0, 0}, {0, 1, 0})}, {-0.1, 0, -0.01}, {0.1, 0, 0.01});
  model.bodies[0].friction = 0.3;
  model.build_contact_laws();
  const double R = 0.5 * mat.diameter, m = mat.mass(), g = 9.81, mu = 0.3, v0 = 0.5;
  State state;
  // Start at the static overlap under its own weight, so that it does not bounce.
  add_particle(state.particles, model.materials, 0, {-0.05, R - m * g / mat.stiffness, 0}, {v0, 0, 0});
  initialize(model, state);
  // Slip of the contact point: v_x + ω_z·R; it falls to zero when rolling starts.
  auto slip = [&] { return state.particles.velocity[0].x + state.particles.angular_velocity[0].z * R; };
  double prev_slip = slip(), prev_t = 0;
  double t_roll = -1, v_roll = 0;
  while (state.time < 0.2) {
    step(model, state);
    const double s = slip();
    if (s <= 0) {
      const double f = prev_slip / (prev_slip - s);
      t_roll = prev_t + f * (state.time - prev_t);
      v_roll = state.particles.velocity[0].x;
      break;
    }
    prev_slip = s;
    prev_t = state.time;
  }
  const double t_expected = 2 * v0 / (7 * mu * g);
  EXPECT_NEAR(t_roll, t_expected, 0.01 * t_expected);
  EXPECT_NEAR(v_roll, 5 * v0 / 7, 0.01 * 5 * v0 / 7);
}

}  // namespace
}  // namespace blendem
