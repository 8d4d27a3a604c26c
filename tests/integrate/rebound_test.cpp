// Binary collisions against the analytic linear spring–dashpot (SPEC §2).
#include <gtest/gtest.h>

#include "blendem/contact/damping.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

struct Collision {
  double restitution = 0;  // measured
  double duration = 0;     // s, measured
};

// Runs until the particles separate; measures the rebound from the normal
// relative velocity before and after, and the contact time.
Collision collide(Model& model, State& state, Vec3 normal, int max_steps) {
  auto normal_speed = [&]() {
    const ParticleStore& p = state.particles;
    Vec3 v = p.velocity[0];
    if (p.size() > 1) v = v - p.velocity[1];
    return dot(v, normal);
  };
  initialize(model, state);
  const double before = normal_speed();
  int contact_steps = 0;
  bool touched = false;
  for (int s = 0; s < max_steps; ++s) {
    step(model, state);
    const bool touching = state.diagnostics.contacts + state.diagnostics.wall_contacts > 0;
    if (touching) {
      touched = true;
      ++contact_steps;
    } else if (touched) {
      break;
    }
  }
  return {-normal_speed() / before, contact_steps * model.time_step};
}

class WallRebound : public ::testing::TestWithParam<double> {};

TEST_P(WallRebound, SphereOnPlaneReboundsWithRestitution) {
  const double e = GetParam();
  Material mat = test::table1_material();
  mat.wall_restitution = e;
  Model model = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.02, 0.01}, DampingMass::effective, false);
  model.gravity = {0, 0, 0};
  const unsigned floor = add_body(model, "floor", {half_space({0, 0, 0}, {0, 1, 0})}, {-0.01, 0, -0.01},
                                  {0.01, 0, 0.01});
  model.bodies[floor].restitution = e;
  model.build_contact_laws();
  const double m = mat.mass();
  const double eta = damping_factor_from_restitution(e) * std::sqrt(m * mat.stiffness);
  const double tc = contact_duration(mat.stiffness, m, eta);
  model.time_step = tc / 500;
  State state;
  add_particle(state.particles, model.materials, 0, {0, 0.5 * mat.diameter + 1e-5, 0}, {0, -1.0, 0});
  const Collision c = collide(model, state, {0, 1, 0}, 100000);
  EXPECT_NEAR(c.restitution, e, 0.005 * e);
  EXPECT_NEAR(c.duration, tc, 0.01 * tc);
}

INSTANTIATE_TEST_SUITE_P(Restitution, WallRebound, ::testing::Values(0.3, 0.6, 0.9));

TEST(WallRebound, DroppedUnderGravityReboundsWithRestitution) {
  Material mat = test::table1_material();
  Model model = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.2, 0.01}, DampingMass::effective, false);
  add_body(model, "floor", {half_space({0, 0, 0}, {0, 1, 0})}, {-0.01, 0, -0.01}, {0.01, 0, 0.01});
  model.build_contact_laws();
  model.time_step = 1e-6;
  State state;
  // Dropped from 0.1 m: it meets the floor at about 1.4 m/s.
  add_particle(state.particles, model.materials, 0, {0, 0.5 * mat.diameter + 0.1, 0});
  initialize(model, state);
  double v_in = 0;
  while (state.diagnostics.wall_contacts == 0) {
    v_in = state.particles.velocity[0].y;
    step(model, state);
  }
  while (state.diagnostics.wall_contacts > 0) step(model, state);
  const double v_out = state.particles.velocity[0].y;
  EXPECT_NEAR(-v_out / v_in, 0.9, 0.005 * 0.9);
}

class PairRebound : public ::testing::TestWithParam<double> {};

TEST_P(PairRebound, HeadOnSpheresReboundWithRestitution) {
  const double e = GetParam();
  Material mat = test::table1_material();
  mat.restitution = e;
  Model model = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}, DampingMass::effective, false);
  model.gravity = {0, 0, 0};
  const double m_eff = 0.5 * mat.mass();
  const double eta = damping_factor_from_restitution(e) * std::sqrt(m_eff * mat.stiffness);
  const double tc = contact_duration(mat.stiffness, m_eff, eta);
  model.time_step = tc / 500;
  State state;
  const double gap = 1e-5;
  add_particle(state.particles, model.materials, 0, {-0.5 * mat.diameter - gap, 0, 0}, {0.5, 0, 0});
  add_particle(state.particles, model.materials, 0, {0.5 * mat.diameter + gap, 0, 0}, {-0.5, 0, 0});
  const Collision c = collide(model, state, {1, 0, 0}, 100000);
  EXPECT_NEAR(c.restitution, e, 0.005 * e);
  EXPECT_NEAR(c.duration, tc, 0.01 * tc);
}

INSTANTIATE_TEST_SUITE_P(Restitution, PairRebound, ::testing::Values(0.3, 0.6, 0.9));

TEST(PairRebound, PaperDampingModeGivesPredictedRestitution) {
  // The paper puts the particle mass m into Eq. 14 for a contact whose
  // effective mass is m/2: the collision is damped more, e ≈ 0.861 (SPEC §2).
  Material mat = test::table1_material();
  Model model = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}, DampingMass::particle, false);
  model.gravity = {0, 0, 0};
  const double m = mat.mass();
  const double eta = damping_factor_from_restitution(0.9) * std::sqrt(m * mat.stiffness);
  const double predicted = restitution_from_damping(mat.stiffness, 0.5 * m, eta);
  EXPECT_NEAR(predicted, 0.861, 0.0005);
  model.time_step = contact_duration(mat.stiffness, 0.5 * m, eta) / 500;
  State state;
  add_particle(state.particles, model.materials, 0, {-0.5 * mat.diameter - 1e-5, 0, 0}, {0.5, 0, 0});
  add_particle(state.particles, model.materials, 0, {0.5 * mat.diameter + 1e-5, 0, 0}, {-0.5, 0, 0});
  const Collision c = collide(model, state, {1, 0, 0}, 100000);
  EXPECT_NEAR(c.restitution, predicted, 0.005 * predicted);
}

}  // namespace
}  // namespace blendem
