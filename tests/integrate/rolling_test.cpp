// A sphere launched sliding on a plane: friction slows it and spins it up until
// it rolls, at t = 2v₀/(7μg) with speed 5v₀/7 (solid sphere, Coulomb friction).
// With the constant rolling torque μ_r·R·F_n, a rolling sphere decelerates at
// (5/7)·μ_r·g and stops after v₀²/(2a): friction and the couple share the
// braking as I/(mR²) = 2/5 says.
#include <gtest/gtest.h>

#include <cmath>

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

struct RollingRun {
  double deceleration = 0;  // m/s², fitted over the middle of the roll
  double distance = 0;      // m, to where the speed first reaches zero
  double time = 0;          // s, when it does
};

// A bead rolling without slip at v0 along x on a floor, each law of the case.
RollingRun roll_to_rest(Model& model, double v0) {
  const Material& mat = model.materials.materials[0];
  const double R = 0.5 * mat.diameter, g = 9.81;
  const double sag = model.materials.contact_model == ContactModel::linear
                         ? mat.mass() * g / mat.stiffness
                         : std::pow(3 * mat.mass() * g / (4 * model.wall(0, 0).effective_modulus * std::sqrt(R)),
                                    2.0 / 3.0);
  State state;
  add_particle(state.particles, model.materials, 0, {-0.05, R - sag, 0}, {v0, 0, 0}, {0, 0, -v0 / R});
  initialize(model, state);
  RollingRun out;
  double t1 = -1, v1 = 0, t2 = -1, v2 = 0, prev_v = v0, prev_x = -0.05, prev_t = 0;
  while (state.time < 10) {
    step(model, state);
    const double v = state.particles.velocity[0].x, x = state.particles.position[0].x;
    if (t1 < 0 && v < 0.75 * v0) t1 = state.time, v1 = v;
    if (t2 < 0 && v < 0.25 * v0) t2 = state.time, v2 = v;
    if (v <= 0) {
      const double f = prev_v / (prev_v - v);
      out.time = prev_t + f * (state.time - prev_t);
      out.distance = prev_x + f * (x - prev_x) + 0.05;
      break;
    }
    prev_v = v, prev_x = x, prev_t = state.time;
  }
  out.deceleration = (v1 - v2) / (t2 - t1);
  return out;
}

TEST(RollingResistance, ConstantTorqueStopsARollingBeadAtThePredictedDistance) {
  const double mu_r = 0.05, v0 = 0.2, g = 9.81;
  const double a = 5.0 / 7.0 * mu_r * g;
  for (const bool hertz : {false, true}) {
    Material mat = test::table1_material();
    mat.rolling_friction = mat.wall_rolling_friction = mu_r;
    mat.youngs_modulus = 5e6, mat.poisson_ratio = 0.3;
    Model model = test::model_with(mat, {-0.1, -0.01, -0.01}, {0.1, 0.01, 0.01});
    model.materials.rolling = RollingModel::constant;
    if (hertz) model.materials.contact_model = ContactModel::hertz_mindlin, model.materials.clamp_normal = false;
    add_body(model, "floor", {half_space({0, 0, 0}, {0, 1, 0})}, {-0.1, 0, -0.01}, {0.1, 0, 0.01});
    model.build_contact_laws();
    const RollingRun r = roll_to_rest(model, v0);
    EXPECT_NEAR(r.deceleration, a, 0.01 * a) << (hertz ? "Hertz–Mindlin" : "linear");
    EXPECT_NEAR(r.distance, v0 * v0 / (2 * a), 0.01 * v0 * v0 / (2 * a)) << (hertz ? "Hertz–Mindlin" : "linear");
    EXPECT_NEAR(r.time, v0 / a, 0.01 * v0 / a) << (hertz ? "Hertz–Mindlin" : "linear");
  }
}

// Without rolling resistance the same bead rolls on at v0 (the control).
TEST(RollingResistance, WithoutItARollingBeadKeepsItsSpeed) {
  Material mat = test::table1_material();
  Model model = test::model_with(mat, {-0.1, -0.01, -0.01}, {0.1, 0.01, 0.01});
  add_body(model, "floor", {half_space({0, 0, 0}, {0, 1, 0})}, {-0.1, 0, -0.01}, {0.1, 0, 0.01});
  model.build_contact_laws();
  const double R = 0.5 * mat.diameter;
  State state;
  add_particle(state.particles, model.materials, 0, {-0.05, R - mat.mass() * 9.81 / mat.stiffness, 0}, {0.2, 0, 0},
               {0, 0, -0.2 / R});
  initialize(model, state);
  while (state.time < 0.05) step(model, state);
  EXPECT_NEAR(state.particles.velocity[0].x, 0.2, 1e-5);
}

// Between two beads the couple is equal and opposite: two beads pressed
// together and spun against each other slow their relative spin, and their
// total angular momentum about their common centre is kept.
TEST(RollingResistance, ThePairsCoupleIsEqualAndOpposite) {
  Material mat = test::table1_material();
  mat.rolling_friction = 0.1;
  Model model = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01});
  model.gravity = {0, 0, 0};
  model.materials.rolling = RollingModel::constant;
  model.materials.materials[0].friction = 0;  // no tangential force: the couple alone
  model.build_contact_laws();
  const double R = 0.5 * mat.diameter, overlap = 2e-5;
  State state;
  add_particle(state.particles, model.materials, 0, {-R + 0.5 * overlap, 0, 0}, {}, {0, 0, 50});
  add_particle(state.particles, model.materials, 0, {R - 0.5 * overlap, 0, 0}, {}, {0, 0, -50});
  initialize(model, state);  // the forces at t = 0, at this overlap
  const Vec3 t0 = state.particles.torque[0], t1 = state.particles.torque[1];
  const double expected = 0.1 * (0.5 * R) * mat.stiffness * overlap;  // μ_r·R*·k·δ
  EXPECT_NEAR(t0.z, -expected, 1e-3 * expected);
  EXPECT_EQ(t0.z, -t1.z);
  EXPECT_EQ(t0.x, 0.0);
  EXPECT_EQ(t0.y, 0.0);
}

}  // namespace
}  // namespace blendem
