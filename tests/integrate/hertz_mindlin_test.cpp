// Hertz–Mindlin collisions against the analytic Hertz impact and the
// impulse balance of an oblique sliding impact (docs/CONTACT_LAWS.md):
// bead–bead of unequal sizes and densities, and bead–wall of another material.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "blendem/contact/damping.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

constexpr double kLargeMaterialsE = 8e6, kSmallE = 5e6;  // Pa

Material bead(double diameter, double density, double youngs_modulus, double poisson_ratio, double restitution) {
  Material m;
  m.diameter = diameter;
  m.density = density;
  m.youngs_modulus = youngs_modulus;
  m.poisson_ratio = poisson_ratio;
  m.restitution = restitution;
  m.wall_restitution = restitution;
  m.friction = 0.3;
  return m;
}

Model hertz_model(std::vector<Material> materials, bool clamp) {
  Model model;
  model.materials.materials = std::move(materials);
  model.materials.contact_model = ContactModel::hertz_mindlin;
  model.materials.clamp_normal = clamp;
  model.domain_min = {-0.01, -0.01, -0.01};
  model.domain_max = {0.01, 0.01, 0.01};
  model.gravity = {0, 0, 0};
  model.build_contact_laws();
  return model;
}

// Hertz's elastic impact at approach speed v: duration 2.868·(m*²/(R*·E*²·v))^(1/5),
// peak overlap (15·m*·v²/(16·E*·√R*))^(2/5) (Johnson, Contact Mechanics §11.4).
double hertz_duration(double m, double R, double E, double v) {
  return 2.868 * std::pow(m * m / (R * E * E * v), 0.2);
}
double hertz_peak_overlap(double m, double R, double E, double v) {
  return std::pow(15 * m * v * v / (16 * E * std::sqrt(R)), 0.4);
}

struct Impact {
  double restitution = 0;  // of the normal relative velocity
  double duration = 0;     // s
  double peak_overlap = 0;  // m
  Vec3 velocity, spin;      // of particle 0 after
};

// Steps until the contact opens; `overlap` gives the contact's overlap now.
template <class Overlap>
Impact run_impact(Model& model, State& state, Vec3 normal, Overlap overlap) {
  auto normal_speed = [&]() {
    Vec3 v = state.particles.velocity[0];
    if (state.particles.size() > 1) v = v - state.particles.velocity[1];
    return dot(v, normal);
  };
  initialize(model, state);
  const double before = normal_speed();
  Impact out;
  int steps_in_contact = 0;
  for (int s = 0; s < 400000; ++s) {
    step(model, state);
    const bool touching = state.diagnostics.contacts + state.diagnostics.wall_contacts > 0;
    out.peak_overlap = std::max(out.peak_overlap, overlap());
    if (touching) ++steps_in_contact;
    if (!touching && steps_in_contact > 0) break;
  }
  out.restitution = -normal_speed() / before;
  out.duration = steps_in_contact * model.time_step;
  out.velocity = state.particles.velocity[0];
  out.spin = state.particles.angular_velocity[0];
  return out;
}

// Two beads of unequal sizes, densities and moduli, head on at v each.
Impact pair_impact(double restitution, double v, bool clamp, double& m_eff, double& R_eff, double& E_eff) {
  const Material a = bead(2e-3, 2500, kLargeMaterialsE, 0.3, restitution);
  const Material b = bead(1.2e-3, 7800, kSmallE, 0.22, restitution);
  Model model = hertz_model({a, b}, clamp);
  m_eff = 1 / (1 / a.mass() + 1 / b.mass());
  R_eff = 1 / (2 / a.diameter + 2 / b.diameter);
  E_eff = 1 / ((1 - 0.3 * 0.3) / kLargeMaterialsE + (1 - 0.22 * 0.22) / kSmallE);
  model.time_step = hertz_duration(m_eff, R_eff, E_eff, 2 * v) / 4000;
  State state;
  const double gap = 1e-6;
  add_particle(state.particles, model.materials, 0, {-0.5 * a.diameter - gap, 0, 0}, {v, 0, 0});
  add_particle(state.particles, model.materials, 1, {0.5 * b.diameter + gap, 0, 0}, {-v, 0, 0});
  const double reach = 0.5 * (a.diameter + b.diameter);
  return run_impact(model, state, {1, 0, 0}, [&] {
    return reach - norm(state.particles.position[0] - state.particles.position[1]);
  });
}

// One bead onto a floor of another material at v, optionally sliding along it at vt.
Impact wall_impact(double restitution, double v, bool clamp, double vt, double friction, double& m_eff,
                   double& R_eff, double& E_eff) {
  Material a = bead(1.5e-3, 2500, kLargeMaterialsE, 0.3, restitution);
  a.wall_youngs_modulus = 2e7, a.wall_poisson_ratio = 0.35;
  Model model = hertz_model({a}, clamp);
  const unsigned floor = add_body(model, "floor", {half_space({0, 0, 0}, {0, 1, 0})}, {-0.01, 0, -0.01},
                                  {0.01, 0, 0.01});
  model.bodies[floor].restitution = restitution;
  model.bodies[floor].friction = friction;
  model.build_contact_laws();
  m_eff = a.mass();
  R_eff = 0.5 * a.diameter;
  E_eff = 1 / ((1 - 0.3 * 0.3) / kLargeMaterialsE + (1 - 0.35 * 0.35) / 2e7);
  model.time_step = hertz_duration(m_eff, R_eff, E_eff, v) / 4000;
  State state;
  add_particle(state.particles, model.materials, 0, {0, R_eff + 1e-6, 0}, {vt, -v, 0});
  return run_impact(model, state, {0, 1, 0}, [&] { return R_eff - state.particles.position[0].y; });
}

TEST(HertzMindlin, PairImpactLastsAndPressesAsHertzSays) {
  for (const double v : {0.2, 1.0}) {
    double m, R, E;
    const Impact c = pair_impact(1.0, v, false, m, R, E);
    EXPECT_NEAR(c.duration, hertz_duration(m, R, E, 2 * v), 0.01 * hertz_duration(m, R, E, 2 * v)) << v;
    EXPECT_NEAR(c.peak_overlap, hertz_peak_overlap(m, R, E, 2 * v), 0.01 * hertz_peak_overlap(m, R, E, 2 * v)) << v;
    EXPECT_NEAR(c.restitution, 1.0, 1e-3) << v;
  }
}

TEST(HertzMindlin, WallImpactLastsAndPressesAsHertzSays) {
  for (const double v : {0.2, 1.0}) {
    double m, R, E;
    const Impact c = wall_impact(1.0, v, false, 0, 0.3, m, R, E);
    EXPECT_NEAR(c.duration, hertz_duration(m, R, E, v), 0.01 * hertz_duration(m, R, E, v)) << v;
    EXPECT_NEAR(c.peak_overlap, hertz_peak_overlap(m, R, E, v), 0.01 * hertz_peak_overlap(m, R, E, v)) << v;
    EXPECT_NEAR(c.restitution, 1.0, 1e-3) << v;
  }
}

class HertzRestitution : public ::testing::TestWithParam<double> {};

// Without the clamp the damping γ = β·√(S·m*) rebounds with exactly e at any speed.
TEST_P(HertzRestitution, PairAndWallReboundWithTheirRestitutionAtAnySpeed) {
  const double e = GetParam();
  for (const double v : {0.1, 1.0}) {
    double m, R, E;
    EXPECT_NEAR(pair_impact(e, v, false, m, R, E).restitution, e, 0.01 * e) << v;
    EXPECT_NEAR(wall_impact(e, v, false, 0, 0.3, m, R, E).restitution, e, 0.01 * e) << v;
  }
}

INSTANTIATE_TEST_SUITE_P(Restitution, HertzRestitution, ::testing::Values(0.3, 0.6, 0.9));

// With the clamp the tail of the contact, where the dashpot would pull, is
// cut: the rebound is livelier than e, the more the lower e (the clamp's cost,
// docs/CONTACT_LAWS.md: e = 0.3 rebounds at about 0.40).
TEST(HertzMindlin, TheClampRaisesTheRebound) {
  double m, R, E;
  const double clamped = pair_impact(0.3, 1.0, true, m, R, E).restitution;
  EXPECT_GT(clamped, 0.38);
  EXPECT_LT(clamped, 0.42);
}

// An oblique impact that slides throughout: the tangential impulse is μ times
// the normal one, J_n = m·(v_n' + v_n): v_t' = v_t − μ·J_n/m and
// ω' = μ·J_n·R/I = 2.5·μ·J_n/(m·R) (Maw, Barber & Fawcett's sliding regime).
TEST(HertzMindlin, ObliqueImpactSlidingThroughoutTakesMuTimesTheNormalImpulse) {
  const double vn = 0.5, vt = 3.0, mu = 0.1;
  double m, R, E;
  const Impact c = wall_impact(0.9, vn, true, vt, mu, m, R, E);
  const double jn = c.velocity.y + vn;  // per unit mass
  ASSERT_GT(c.velocity.y, 0.0);
  EXPECT_NEAR(c.velocity.x, vt - mu * jn, 0.01 * mu * jn);
  // The spin about z: the floor's friction (−x) at the contact (−y) turns the bead negatively.
  EXPECT_NEAR(c.spin.z, -2.5 * mu * jn / R, 0.01 * 2.5 * mu * jn / R);
  EXPECT_NEAR(c.spin.x, 0.0, 1e-9);
}

// The sticking regime: an oblique impact whose contact sticks for most of its
// time, against the same Hertz–Mindlin equations integrated here
// independently (RK4, 20 000 steps a contact): overlap δ, the centre's
// velocity, the spin ω_z and the tangential spring s, with the contact
// point's slip v_x + ω_z·R. Where F_n nears zero, at the contact's ends, the
// Coulomb limit still binds: there s is set back onto it after each step.
struct Rebound {
  double vx = 0, vy = 0, wz = 0;
  double sliding_share = 0;  // of the contact's steps
};
Rebound mindlin_reference(double m, double R, double E, double G, double beta, double vn, double vt, double mu) {
  const double I = 0.4 * m * R * R;
  using Y = std::array<double, 5>;  // {δ, v_x, v_y, ω_z, s}; δ grows while v_y < 0
  struct Forces { double fn, ft, st, gt, slip; };
  const auto forces = [&](const Y& y) {
    const double a = std::sqrt(R * std::max(y[0], 0.0));
    const double sn = 2 * E * a, st = 8 * G * a, gt = beta * std::sqrt(st * m);
    const double slip = y[1] + y[3] * R;
    return Forces{2.0 / 3.0 * sn * y[0] - beta * std::sqrt(sn * m) * y[2], -st * y[4] - gt * slip, st, gt, slip};
  };
  const auto rate = [&](const Y& y) {
    const Forces f = forces(y);
    return Y{-y[2], f.ft / m, f.fn / m, R * f.ft / I, f.slip};
  };
  Y y{0, vt, -vn, 0, 0};
  const double h = hertz_duration(m, R, E, vn) / 20000;
  int steps = 0, sliding = 0;
  for (; steps < 100000 && (steps == 0 || y[0] > 0); ++steps) {
    const Y k1 = rate(y);
    Y t;
    for (int i = 0; i < 5; ++i) t[i] = y[i] + 0.5 * h * k1[i];
    const Y k2 = rate(t);
    for (int i = 0; i < 5; ++i) t[i] = y[i] + 0.5 * h * k2[i];
    const Y k3 = rate(t);
    for (int i = 0; i < 5; ++i) t[i] = y[i] + h * k3[i];
    const Y k4 = rate(t);
    for (int i = 0; i < 5; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    const Forces f = forces(y);
    if (y[0] > 0 && std::fabs(f.ft) > mu * std::fabs(f.fn)) {
      y[4] = -(std::copysign(mu * std::fabs(f.fn), f.ft) + f.gt * f.slip) / f.st;
      ++sliding;
    }
  }
  return {y[1], y[2], y[3], static_cast<double>(sliding) / steps};
}

TEST(HertzMindlin, ObliqueImpactThatSticksMatchesTheEquationsIntegratedIndependently) {
  const double vn = 0.5, vt = 0.2, mu = 0.5, e = 0.6;
  double m, R, E;
  const Impact c = wall_impact(e, vn, false, vt, mu, m, R, E);
  const double G = 1 / (2 * (2 - 0.3) * (1 + 0.3) / kLargeMaterialsE + 2 * (2 - 0.35) * (1 + 0.35) / 2e7);
  const double beta = std::sqrt(5.0 / 6.0) * 2 * -std::log(e) / std::sqrt(std::log(e) * std::log(e) + M_PI * M_PI);
  const Rebound ref = mindlin_reference(m, R, E, G, beta, vn, vt, mu);
  ASSERT_LT(ref.sliding_share, 0.1);  // it sticks for most of the contact
  // The contact gripped: it leaves with far less slip than it came with
  // (sliding throughout would leave vt − 3.5·μ·J_n/m, here about 0.2 − 1.4 < 0).
  std::printf("sticking: slip %.4g m/s in, %.4g out; v_x %.5g, ω_z %.5g (reference %.5g, %.5g), sliding share %.3f\n",
              vt, ref.vx + ref.wz * R, c.velocity.x, c.spin.z, ref.vx, ref.wz, ref.sliding_share);
  EXPECT_NEAR(c.velocity.y, ref.vy, 0.01 * std::fabs(ref.vy));
  EXPECT_NEAR(c.velocity.x, ref.vx, 0.01 * std::fabs(ref.vx));
  EXPECT_NEAR(c.spin.z, ref.wz, 0.01 * std::fabs(ref.wz));
}

}  // namespace
}  // namespace blendem
