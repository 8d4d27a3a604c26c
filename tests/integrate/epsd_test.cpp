// The EPSD rolling spring–dashpot ("type C", contact_law.hpp). A bead on an
// incline of angle θ with sliding friction μ > tan θ: held at rest it needs a
// rolling couple m·g·R·sin θ against a cap of μ_r·R·F_n = μ_r·R·m·g·cos θ,
// so it stays at rest below tan θ = μ_r, and above it rolls with the couple
// at its cap: a = (5/7)·g·(sin θ − μ_r·cos θ), the sphere's I/(mR²) = 2/5.
// The constant torque of "type A" is zero at zero spin and cannot hold a bead.
#include <gtest/gtest.h>

#include <cmath>

#include "support/scenario.hpp"

namespace blendem {
namespace {

constexpr double kG = 9.81;

struct InclineRun {
  double start_x = 0;        // m, along the slope
  double travel = 0;         // m, along the slope, at the end
  double creep = 0;          // m, along the slope, over the second half
  double speed = 0;          // m/s, at the end
  double acceleration = 0;   // m/s², fitted over the second half
  double windup = 0;         // m, R·θ_r of the rolling spring holding the bead: R·(R·m·g·sin θ)/k_r
};

// A bead at rest on the floor y = 0 under gravity tilted by θ about z, for `duration` seconds.
InclineRun on_incline(double tan_theta, double mu_r, bool hertz, double duration, RollingModel law) {
  Material mat = test::table1_material();
  mat.rolling_friction = mat.wall_rolling_friction = mu_r;
  mat.friction = mat.wall_friction = 0.5;
  mat.youngs_modulus = 5e6, mat.poisson_ratio = 0.3;
  Model model = test::model_with(mat, {-0.5, -0.01, -0.01}, {0.5, 0.01, 0.01});
  model.materials.rolling = law;
  if (hertz) model.materials.contact_model = ContactModel::hertz_mindlin, model.materials.clamp_normal = false;
  const double theta = std::atan(tan_theta);
  model.gravity = {kG * std::sin(theta), -kG * std::cos(theta), 0};
  add_body(model, "floor", {half_space({0, 0, 0}, {0, 1, 0})}, {-0.5, 0, -0.01}, {0.5, 0, 0.01});
  model.build_contact_laws();
  const double R = 0.5 * mat.diameter, weight = mat.mass() * kG * std::cos(theta);
  const double sag = hertz ? std::pow(3 * weight / (4 * model.wall(0, 0).effective_modulus * std::sqrt(R)), 2.0 / 3.0)
                           : weight / mat.stiffness;
  State state;
  add_particle(state.particles, model.materials, 0, {-0.4, R - sag, 0}, {});
  initialize(model, state);
  InclineRun out;
  out.start_x = state.particles.position[0].x;
  double t_half = -1, v_half = 0, x_half = 0;
  while (state.time < duration) {
    step(model, state);
    if (t_half < 0 && state.time >= 0.5 * duration)
      t_half = state.time, v_half = state.particles.velocity[0].x, x_half = state.particles.position[0].x;
  }
  out.creep = state.particles.position[0].x - x_half;
  out.travel = state.particles.position[0].x - out.start_x;
  out.speed = norm(state.particles.velocity[0]);
  out.acceleration = (state.particles.velocity[0].x - v_half) / (state.time - t_half);
  const double kn = hertz ? weight / sag : mat.stiffness;  // the law's k_n = F_n/δ (contact_law.hpp)
  const double kr = 2.25 * kn * mu_r * mu_r * R * R;
  out.windup = R * (R * mat.mass() * kG * std::sin(theta)) / kr;
  return out;
}

TEST(EpsdRolling, ABeadOnAnInclineBelowTanThetaEqualsMuRStaysAtRest) {
  const double mu_r = 0.1;
  for (const bool hertz : {false, true}) {
    const InclineRun r = on_incline(0.8 * mu_r, mu_r, hertz, 0.4, RollingModel::epsd);
    const char* law = hertz ? "Hertz–Mindlin" : "linear";
    // Free, it would have rolled (5/14)·g·sin θ·t² ≈ 22 mm. Held, it moves by the
    // spring's windup (and some slip at the cap while it first swings), then not at all.
    EXPECT_GT(r.travel, r.windup) << law;
    EXPECT_LT(r.travel, 2 * r.windup) << law;
    EXPECT_LT(std::fabs(r.creep), 1e-9) << law;
    EXPECT_LT(r.speed, 1e-9) << law;
  }
}

TEST(EpsdRolling, ABeadOnAnInclineAboveTanThetaEqualsMuRRollsAtTheCappedRate) {
  const double mu_r = 0.1;
  for (const bool hertz : {false, true}) {
    const double tan_theta = 1.2 * mu_r, theta = std::atan(tan_theta);
    const InclineRun r = on_incline(tan_theta, mu_r, hertz, 0.4, RollingModel::epsd);
    const double a = 5.0 / 7.0 * kG * (std::sin(theta) - mu_r * std::cos(theta));
    EXPECT_NEAR(r.acceleration, a, 0.01 * a) << (hertz ? "Hertz–Mindlin" : "linear");
  }
}

// The control: the constant torque of "type A" does not hold the bead that EPSD holds.
TEST(EpsdRolling, TheConstantTorqueLetsTheSameBeadCreep) {
  const InclineRun r = on_incline(0.08, 0.1, false, 0.4, RollingModel::constant);
  EXPECT_GT(r.creep, 1e-7);  // 3 µm over the second half, and going on
}

// Two beads pressed together, one spun against the other with no friction
// to couple them otherwise: the rolling spring winds up at k_r·w·Δt a step
// (k_r = 2.25·k_n·μ_r²·R*²) while it is below its cap, the couple on the two
// equal and opposite; the dashpot adds −C_r·w on top.
TEST(EpsdRolling, ThePairsSpringWindsAtKrAndIsEqualAndOpposite) {
  Material mat = test::table1_material();
  mat.rolling_friction = 0.1;
  mat.friction = 0;
  Model model = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01});
  model.gravity = {0, 0, 0};
  model.materials.rolling = RollingModel::epsd;
  model.materials.rolling_damping = 0;  // the spring alone
  model.build_contact_laws();
  const double R = 0.5 * mat.diameter, overlap = 2e-5, w = 0.05;
  State state;
  add_particle(state.particles, model.materials, 0, {-R + 0.5 * overlap, 0, 0}, {}, {0, 0, w});
  add_particle(state.particles, model.materials, 0, {R - 0.5 * overlap, 0, 0}, {}, {0, 0, -w});
  initialize(model, state);  // one evaluation at t = 0: the spring after one Δt
  const double r_eff = 0.5 * R, kr = 2.25 * mat.stiffness * 0.1 * 0.1 * r_eff * r_eff;
  const double expected = -kr * (2 * w) * model.time_step;
  const Vec3 t0 = state.particles.torque[0], t1 = state.particles.torque[1];
  EXPECT_NEAR(t0.z, expected, 1e-12 * std::fabs(expected));
  EXPECT_EQ(t0.z, -t1.z);
  EXPECT_EQ(t0.x, 0.0);
  EXPECT_EQ(t0.y, 0.0);
  EXPECT_LT(std::fabs(expected), 0.1 * r_eff * mat.stiffness * overlap);  // below the cap
}

// A state stepped under a law without the rolling spring, then initialized
// under EPSD (or back), starts its contacts' histories afresh at the new
// width; resuming it as a checkpoint of the other law is refused.
TEST(EpsdRolling, AStateOfAnotherLawStartsItsHistoriesAfreshAndIsNotResumed) {
  Material mat = test::table1_material();
  mat.rolling_friction = mat.wall_rolling_friction = 0.1;
  Model plain = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01});
  plain.gravity = {0, 0, 0};
  Model epsd = plain;
  epsd.materials.rolling = RollingModel::epsd;
  epsd.build_contact_laws();
  const double R = 0.5 * mat.diameter, overlap = 2e-5;
  State state;
  add_particle(state.particles, plain.materials, 0, {-R + 0.5 * overlap, 0, 0}, {0, 0.01, 0}, {0, 0, 5});
  add_particle(state.particles, plain.materials, 0, {R - 0.5 * overlap, 0, 0}, {});
  initialize(plain, state);
  advance(plain, state, 2);  // the pair still touching (it parts after about 7 steps)
  ASSERT_EQ(state.neighbors.history_width, kTangentialHistory);
  State resumed = state;
  EXPECT_THROW(resume(epsd, resumed), std::invalid_argument);
  initialize(epsd, state);
  EXPECT_EQ(state.neighbors.history_width, kRollingHistory);
  EXPECT_TRUE(state.particles.rolling_history);
  advance(epsd, state, 2);
  double wound = 0;  // the one pair's rolling spring, in whichever row lists it
  const NeighborList& list = state.neighbors;
  for (std::size_t row = 0; row < list.row_count(); ++row)
    for (std::uint32_t k = 0; k < list.row_length[row]; ++k) wound += norm(list.rolling_spring(list.slot(row, k)));
  EXPECT_GT(wound, 0.0);
  initialize(plain, state);  // and back: no rolling springs kept
  EXPECT_EQ(state.neighbors.history_width, kTangentialHistory);
  EXPECT_FALSE(state.particles.rolling_history);
  EXPECT_TRUE(state.particles.wall_rolling.empty());
}

}  // namespace
}  // namespace blendem
