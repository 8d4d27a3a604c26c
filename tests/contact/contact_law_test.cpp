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

}  // namespace
}  // namespace blendem
