// The simplified JKR cohesion (LIGGGHTS's sjkr, docs/CONTACT_LAWS.md): the
// attraction k_c·A over the area where the surfaces cross, on the Hertz
// spring. The pull-off force, the largest net attraction as a contact is
// pulled apart, against its analytic maximum for bead–bead and bead–wall.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "support/scenario.hpp"

namespace blendem {
namespace {

constexpr double kE = 5e6, kNu = 0.3, kCohesion = 1e5;  // Pa, –, J/m³

Material cohesive_bead() {
  Material m = test::table1_material();
  m.youngs_modulus = kE, m.poisson_ratio = kNu;
  m.cohesion_energy_density = m.wall_cohesion_energy_density = kCohesion;
  return m;
}

Model cohesive_model(bool with_floor) {
  Model model = test::model_with(cohesive_bead(), {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01});
  model.gravity = {0, 0, 0};
  model.materials.contact_model = ContactModel::hertz_mindlin;
  model.materials.clamp_normal = false;
  model.materials.cohesion = CohesionModel::sjkr;
  if (with_floor) add_body(model, "floor", {half_space({0, 0, 0}, {0, 1, 0})}, {-0.01, 0, -0.01}, {0.01, 0, 0.01});
  model.build_contact_laws();
  return model;
}

// The largest value of f on (0, hi), by golden sections (f has one maximum there).
double maximum_of(const std::function<double(double)>& f, double hi) {
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double a = 0, b = hi;
  for (int k = 0; k < 200; ++k) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    (f(c) > f(d) ? b : a) = f(c) > f(d) ? d : c;
  }
  return f(0.5 * (a + b));
}

// The kernel's net attraction on bead 0 at overlap δ, at rest (no dashpot, no spring).
double pair_attraction(double overlap) {
  Model model = cohesive_model(false);
  const double R = 0.5 * model.materials.materials[0].diameter;
  State state;
  add_particle(state.particles, model.materials, 0, {-R + 0.5 * overlap, 0, 0});
  add_particle(state.particles, model.materials, 0, {R - 0.5 * overlap, 0, 0});
  initialize(model, state);
  return state.particles.force[0].x;  // bead 0 is on the −x side: attraction pulls it to +x
}

double wall_attraction(double overlap) {
  Model model = cohesive_model(true);
  const double R = 0.5 * model.materials.materials[0].diameter;
  State state;
  add_particle(state.particles, model.materials, 0, {0, R - overlap, 0});
  initialize(model, state);
  return -state.particles.force[0].y;
}

TEST(Cohesion, PairPullOffForceIsTheLawsMaximumAttraction) {
  const Material m = cohesive_bead();
  const double R = 0.5 * m.diameter, Rs = 0.5 * R;
  const double Es = 1 / (2 * (1 - kNu * kNu) / kE);
  // F(δ) = k_c·π·(R·δ − δ²/4) − 4/3·E*·√R*·δ^{3/2}: the exact crossing area of two equal spheres.
  const auto analytic = [&](double d) {
    return kCohesion * M_PI * (R * d - 0.25 * d * d) - 4.0 / 3.0 * Es * std::sqrt(Rs) * std::pow(d, 1.5);
  };
  const double expected = maximum_of(analytic, 1e-4);
  EXPECT_GT(expected, 5 * m.mass() * 9.81);  // cohesive: it holds several weights
  double measured = 0;
  for (int k = 1; k <= 400; ++k) measured = std::max(measured, pair_attraction(2e-5 * k / 400));
  EXPECT_NEAR(measured, expected, 0.01 * expected);
  EXPECT_NEAR(pair_attraction(3e-6), analytic(3e-6), 1e-9 * expected);  // the force itself, to round-off
}

TEST(Cohesion, WallPullOffForceIsTheLawsMaximumAttraction) {
  const Material m = cohesive_bead();
  const double R = 0.5 * m.diameter;
  const double Es = 1 / (2 * (1 - kNu * kNu) / kE);
  // F(δ) = k_c·π·(R² − (R−δ)²) − 4/3·E*·√R·δ^{3/2}.
  const auto analytic = [&](double d) {
    return kCohesion * M_PI * (R * R - (R - d) * (R - d)) - 4.0 / 3.0 * Es * std::sqrt(R) * std::pow(d, 1.5);
  };
  const double expected = maximum_of(analytic, 1e-4);
  double measured = 0;
  for (int k = 1; k <= 400; ++k) measured = std::max(measured, wall_attraction(4e-5 * k / 400));
  EXPECT_NEAR(measured, expected, 0.01 * expected);
  EXPECT_NEAR(wall_attraction(3e-6), analytic(3e-6), 1e-9 * expected);
}

// Apart, nothing: the attraction acts only where the surfaces cross.
TEST(Cohesion, BeadsApartFeelNothing) { EXPECT_EQ(pair_attraction(-1e-7), 0.0); }

}  // namespace
}  // namespace blendem
