#include "blendem/contact/contact_law.hpp"

#include <gtest/gtest.h>

#include "blendem/contact/damping.hpp"

namespace blendem {
namespace {

TEST(ContactLaw, PaperDampingCoefficientForTable1) {
  // SPEC §2: the paper inserts the particle mass: η = 4.46e-3 N·s/m for Table 1.
  const double m = 2500 * 3.14159265358979 * 1.5e-3 * 1.5e-3 * 1.5e-3 / 6;
  const double eta = damping_factor_from_restitution(0.9) * std::sqrt(m * 1000);
  EXPECT_NEAR(eta, 4.46e-3, 0.005e-3);
  EXPECT_NEAR(critical_time_step(m, 1000), 4.2e-5, 0.05e-5);
}

TEST(ContactLaw, SlidingCapsTangentialForceAtCoulombLimit) {
  const ContactLaw law{1000, 0.0, 0.3, true};
  ContactGeometry g{{0, 1, 0}, 1e-4, {1.0, 0, 0}, 0.0};
  Vec3 spring{};
  ContactForce f{};
  for (int s = 0; s < 100; ++s) f = evaluate_contact(law, g, 1e-5, spring);
  EXPECT_NEAR(f.normal_magnitude, 0.1, 1e-12);
  EXPECT_NEAR(norm(f.tangential), 0.3 * 0.1, 1e-12);
  EXPECT_LT(f.tangential.x, 0);  // opposes the sliding
  // The spring agrees with the capped force: F_T = −k·δ_T (no damping here).
  EXPECT_NEAR(-law.stiffness * spring.x, f.tangential.x, 1e-12);
}

TEST(ContactLaw, ClampKeepsNormalForceRepulsive) {
  ContactLaw law{1000, damping_factor_from_restitution(0.3), 0.0, true};
  const ContactGeometry separating{{0, 1, 0}, 1e-7, {0, 5.0, 0}, damping_coefficient(law, 1e-6)};
  Vec3 spring{};
  EXPECT_EQ(evaluate_contact(law, separating, 1e-5, spring).normal_magnitude, 0.0);
  law.clamp_normal = false;
  EXPECT_LT(evaluate_contact(law, separating, 1e-5, spring).normal_magnitude, 0.0);
}

TEST(ContactLaw, SpringIsTurnedIntoTheNewTangentPlaneKeepingItsLength) {
  const ContactLaw law{1000, 0.0, 10.0, true};
  Vec3 spring{1e-6, 0, 0};
  const double c = std::cos(0.3), s = std::sin(0.3);
  // New normal tilted in the x–y plane; zero relative velocity.
  const ContactGeometry g{{s, c, 0}, 1e-4, {0, 0, 0}, 0.0};
  evaluate_contact(law, g, 1e-5, spring);
  EXPECT_NEAR(norm(spring), 1e-6, 1e-18);
  EXPECT_NEAR(dot(spring, g.normal), 0.0, 1e-18);
}

// The slider with a dashpot (Eq. 4): once the bead slides, the spring is
// reset so that spring and dashpot together give the capped force,
// δ_T = −(F_T + η·v_T)/k, not −F_T/k; with η = 0.02 N·s/m and
// |v_T| = 0.5 m/s the dashpot alone is a third of the Coulomb limit, so a
// reset that forgot it would be off by 0.01 N / k = 10 µm.
TEST(ContactLaw, SlidingWithDampingResetsTheSpringToAgreeWithSpringAndDashpot) {
  const ContactLaw law{1000, 0.5, 0.3, true};
  const double eta = 0.02, dt = 1e-5;
  const Vec3 vt{0.3, 0, 0.4};
  const ContactGeometry g{{0, 1, 0}, 1e-4, vt + Vec3{0, -0.01, 0}, eta};  // approaching at 1 cm/s
  Vec3 spring{};
  ContactForce f{};
  // Sticks first (|F_T| = (k·Δt + η)·|v_T| = 0.015 N below μ·F_N), slides from step 5 on.
  f = evaluate_contact(law, g, dt, spring);
  EXPECT_NEAR(norm(f.tangential), (1000 * dt + eta) * 0.5, 1e-15);
  for (int s = 1; s < 100; ++s) f = evaluate_contact(law, g, dt, spring);
  // F_N = k·δ_N − η·v_N = 0.1 + 0.0002 N; the slider holds |F_T| = μ·F_N = 0.03006 N against v_T.
  EXPECT_NEAR(f.normal_magnitude, 0.1002, 1e-15);
  const Vec3 ft_expected = -0.3 * 0.1002 * Vec3{0.6, 0, 0.8};
  EXPECT_NEAR(f.tangential.x, ft_expected.x, 1e-15);
  EXPECT_NEAR(f.tangential.y, 0.0, 1e-18);
  EXPECT_NEAR(f.tangential.z, ft_expected.z, 1e-15);
  // δ_T = −(F_T + η·v_T)/k: (12.036, 0, 16.048) µm.
  EXPECT_NEAR(spring.x, -(ft_expected.x + eta * vt.x) / 1000, 1e-17);
  EXPECT_NEAR(spring.z, -(ft_expected.z + eta * vt.z) / 1000, 1e-17);
  EXPECT_NEAR(spring.x, 12.036e-6, 1e-12);
  EXPECT_NEAR(spring.z, 16.048e-6, 1e-12);
  EXPECT_NEAR(spring.y, 0.0, 1e-20);
}

}  // namespace
}  // namespace blendem
