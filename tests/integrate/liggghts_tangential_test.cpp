// `tangential = "liggghts"`: LIGGGHTS 3.x's three tangential choices
// (ContactLaw::liggghts_tangential, docs/CONTACT_LAWS.md) against the default
// (LAMMPS's gran/hertz/history), each where the two part: the Coulomb test of
// the spring alone with the dashpot added only while sticking, the spring
// projected into the tangent plane without keeping its length, and the lever
// arm R − δ/2. The comparison with LIGGGHTS itself is by hand
// (tools/peer_liggghts_hertz.py --tangential liggghts, BENCHMARKS.md).
#include <gtest/gtest.h>

#include <cmath>

#include "blendem/contact/contact_law.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

constexpr ContactCoefficients kC{1000, 0.05, 800, 0.04};  // kn, gn, kt, gt
constexpr double kOverlap = 1e-5, kDt = 1e-5, kMu = 0.3;

ContactForceParts force(Vec3 g, Vec3 spring, bool liggghts) {
  return contact_force(kC, kMu, 0.0, kOverlap, 0, 0, 1, g.x, g.y, g.z, kDt, spring.x, spring.y, spring.z, false, 0,
                       liggghts);
}

TEST(LiggghtsTangential, TheSpringAloneIsTestedAndItsDashpotAddsWhileItSticks) {
  // F_n = 0.01 N, the cap 3 mN; the spring's force 0.8 mN; the dashpot's 4 mN.
  const Vec3 g{0.1, 0, 0}, s0{-1e-6, 0, 0};
  const double fn = kC.kn * kOverlap, s = s0.x + kDt * g.x;
  const ContactForceParts lammps = force(g, s0, false), liggghts = force(g, s0, true);
  EXPECT_DOUBLE_EQ(lammps.fn, fn);
  // Spring and dashpot together pass the cap: capped, the spring reset to agree.
  EXPECT_NEAR(std::hypot(lammps.ftx, lammps.fty), kMu * fn, 1e-15);
  EXPECT_NEAR(lammps.sx, -(lammps.ftx + kC.gt * g.x) / kC.kt, 1e-18);
  // The spring alone does not: it sticks, and the dashpot adds past the cap.
  EXPECT_NEAR(liggghts.ftx, -kC.kt * s - kC.gt * g.x, 1e-15);
  EXPECT_GT(std::fabs(liggghts.ftx), kMu * fn);
  EXPECT_DOUBLE_EQ(liggghts.sx, s);
}

TEST(LiggghtsTangential, ASlidingSpringIsCappedAloneAndNoDashpotActs) {
  // The spring's force 8 mN past the 3 mN cap, the dashpot's across it.
  const Vec3 g{0, 0.1, 0}, s0{-1e-5, 0, 0};
  const double fn = kC.kn * kOverlap;
  const ContactForceParts lammps = force(g, s0, false), liggghts = force(g, s0, true);
  // LIGGGHTS: along the advanced spring s₀ + Δt·g alone, its length μ·F_n,
  // the spring its force's.
  const Vec3 s = s0 + kDt * g;
  EXPECT_NEAR(liggghts.ftx, -kMu * fn * s.x / norm(s), 1e-15);
  EXPECT_NEAR(liggghts.fty, -kMu * fn * s.y / norm(s), 1e-15);
  EXPECT_NEAR(liggghts.sx, -liggghts.ftx / kC.kt, 1e-18);
  EXPECT_NEAR(liggghts.sy, -liggghts.fty / kC.kt, 1e-18);
  // LAMMPS: along spring and dashpot together, the dashpot's 4 mN turning it.
  EXPECT_NEAR(std::hypot(lammps.ftx, lammps.fty), kMu * fn, 1e-15);
  EXPECT_LT(lammps.fty, -1e-3);
}

TEST(LiggghtsTangential, TheSpringIsProjectedWithoutKeepingItsLength) {
  const Vec3 s0{3e-7, 0, 4e-7};  // out of the plane z = 0 (n along z)
  const ContactForceParts lammps = force({}, s0, false), liggghts = force({}, s0, true);
  EXPECT_DOUBLE_EQ(std::hypot(lammps.sx, lammps.sy, lammps.sz), 5e-7);
  EXPECT_DOUBLE_EQ(std::hypot(liggghts.sx, liggghts.sy, liggghts.sz), 3e-7);
  EXPECT_EQ(liggghts.sz, 0.0);
}

// Two beads pressed together, one sliding past the other: the tangential
// force's torque on each is its lever, R or R − δ/2, times the force.
TEST(LiggghtsTangential, TheLeverArmIsRMinusHalfTheOverlap) {
  for (const bool liggghts : {false, true}) {
    Material mat = test::table1_material();
    Model model = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01});
    model.gravity = {0, 0, 0};
    model.materials.liggghts_tangential = liggghts;
    model.build_contact_laws();
    const double R = 0.5 * mat.diameter, overlap = 2e-5;
    State state;
    add_particle(state.particles, model.materials, 0, {-R + 0.5 * overlap, 0, 0}, {0, 0.01, 0});
    add_particle(state.particles, model.materials, 0, {R - 0.5 * overlap, 0, 0}, {});
    initialize(model, state);
    const Vec3 f = state.particles.force[0], t = state.particles.torque[0];
    ASSERT_GT(std::fabs(f.y), 0.0);
    const double lever = liggghts ? R - 0.5 * overlap : R;
    EXPECT_NEAR(t.z, lever * f.y, 1e-12 * std::fabs(lever * f.y)) << (liggghts ? "LIGGGHTS" : "LAMMPS");
    EXPECT_NEAR(state.particles.torque[1].z, lever * f.y, 1e-12 * std::fabs(lever * f.y));
  }
}

}  // namespace
}  // namespace blendem
