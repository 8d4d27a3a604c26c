// The overlap guard (integrate/guards.hpp): a pinch beyond guards.max_overlap
// is tolerated for guards.overlap_hold, an overlap that stays beyond it stops
// the run, and one beyond guards.hard_overlap stops it at once; the deepest
// contact is recorded with where it was.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "blendem/io/checkpoint.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

struct Impact {
  Model model;
  State state;
};

// A Table 1 bead (1.5 mm, 1000 N/m) thrown at a floor at `speed`: the
// undamped peak overlap is speed·√(m/k), 35% of d at 8 m/s, held for about
// half the contact time π·√(m/k) = 0.21 ms.
Impact impact(double speed, double height = 0.5 * 1.5e-3 + 1e-5) {
  Impact s;
  Material mat = test::table1_material();
  s.model = test::model_with(mat, {-0.01, -0.01, -0.01}, {0.01, 0.02, 0.01}, DampingMass::effective, false);
  s.model.gravity = {0, 0, 0};
  add_body(s.model, "floor", {half_space({0, 0, 0}, {0, 1, 0})}, {-0.01, 0, -0.01}, {0.01, 0, 0.01});
  s.model.build_contact_laws();
  s.model.time_step = 1e-6;
  add_particle(s.state.particles, s.model.materials, 0, {0, height, 0}, {0, -speed, 0});
  initialize(s.model, s.state);
  return s;
}

// Steps until the bead has left the floor again; the deepest overlap seen.
double run_through(Impact& s) {
  double deepest = 0;
  bool touched = false;
  for (int k = 0; k < 5000; ++k) {
    step(s.model, s.state);
    deepest = std::max(deepest, s.state.diagnostics.max_overlap_fraction);
    const bool touching = s.state.diagnostics.wall_contacts > 0;
    if (touched && !touching) break;
    touched = touched || touching;
  }
  return deepest;
}

std::string fault_of(Impact& s) {
  try {
    run_through(s);
  } catch (const StepFault& e) {
    return e.what();
  }
  return "";
}

TEST(OverlapGuard, APinchShorterThanTheHoldIsTolerated) {
  Impact s = impact(8.0);
  ASSERT_EQ(s.model.guards.max_overlap_fraction, 0.2);
  ASSERT_TRUE(std::isinf(s.model.guards.overlap_hold));  // the default: a held pinch alone never stops a run
  s.model.guards.overlap_hold = 0.01;
  const double deepest = run_through(s);
  EXPECT_GT(deepest, 0.3);  // well beyond the 20% limit, for some 100 steps
  EXPECT_LT(deepest, 0.36);
  EXPECT_GT(s.state.particles.velocity[0].y, 0);  // it rebounded
  EXPECT_EQ(s.state.overlap_beyond_steps, 0u);
  // One stretch beyond the limit, some 100 steps of the ~210 of the contact.
  EXPECT_EQ(s.state.work.overlap_excursions, 1u);
  EXPECT_GT(s.state.work.longest_overlap_excursion, 60u);
  EXPECT_LT(s.state.work.longest_overlap_excursion, 150u);
  // The deepest contact of the run, with where it was.
  const OverlapRecord& r = s.state.work.deepest_of_run;
  EXPECT_EQ(r.fraction, deepest);
  EXPECT_TRUE(r.with_wall);
  EXPECT_EQ(r.partner_id, 0u);  // the floor's only shape
  EXPECT_NEAR(r.position.y, (0.5 - r.fraction) * 1.5e-3, 1e-12);
  EXPECT_NEAR(r.time, static_cast<double>(r.step) * 1e-6, 1e-15);
}

TEST(OverlapGuard, WithoutHoldTheFirstStepBeyondTheLimitStops) {
  Impact s = impact(8.0);
  s.model.guards.overlap_hold = 0;
  const std::string why = fault_of(s);
  EXPECT_NE(why.find("beyond 20% (guards.max_overlap) for 1 steps in a row"), std::string::npos) << why;
  EXPECT_NE(why.find("guards.overlap_hold"), std::string::npos) << why;
  EXPECT_NE(why.find("wall 'floor'"), std::string::npos) << why;
  EXPECT_GT(s.state.diagnostics.max_overlap_fraction, 0.2);
  EXPECT_EQ(s.state.overlap_beyond_steps, 1u);
}

TEST(OverlapGuard, APinchLongerThanTheHoldStops) {
  // 30 µs beyond 20% is less than the impact's ~100 µs there.
  Impact s = impact(8.0);
  s.model.guards.overlap_hold = 30e-6;
  const std::string why = fault_of(s);
  EXPECT_NE(why.find("for 31 steps in a row"), std::string::npos) << why;
  EXPECT_EQ(s.state.overlap_beyond_steps, 31u);
  EXPECT_LT(s.state.diagnostics.max_overlap_fraction, 0.36);
}

TEST(OverlapGuard, BeyondTheHardLimitStopsAtOnce) {
  Impact s = impact(8.0);
  s.model.guards.hard_overlap_fraction = 0.25;
  const std::string why = fault_of(s);
  EXPECT_NE(why.find("above the hard limit of 25% (guards.hard_overlap)"), std::string::npos) << why;
  EXPECT_GT(s.state.diagnostics.max_overlap_fraction, 0.25);
  EXPECT_LT(s.state.diagnostics.max_overlap_fraction, 0.25 + 0.01);  // the first step beyond it
}

TEST(OverlapGuard, AnOverlapHeldUnderLoadStopsAfterTheHold) {
  // Pressed into the floor by a load that holds it at 25% of d, from there.
  Impact s = impact(0.0, 0.25 * 1.5e-3);
  const double m = s.model.materials.materials[0].mass(), k = s.model.materials.materials[0].stiffness;
  s.model.gravity = {0, -0.25 * 1.5e-3 * k / m, 0};
  s.model.guards.overlap_hold = 1e-3;
  const std::string why = fault_of(s);
  EXPECT_NE(why.find("for 1001 steps in a row"), std::string::npos) << why;
  EXPECT_NEAR(s.state.diagnostics.max_overlap_fraction, 0.25, 1e-6);
  EXPECT_EQ(s.state.step, 1001u);
}

// The default: a pinch held by a load (as a blade holds a bead against a
// wall for as long as it carries it) is counted and never stops the run.
TEST(OverlapGuard, ByDefaultAHeldPinchIsReportedAndNeverStopsTheRun) {
  Impact s = impact(0.0, 0.25 * 1.5e-3);
  const double m = s.model.materials.materials[0].mass(), k = s.model.materials.materials[0].stiffness;
  s.model.gravity = {0, -0.25 * 1.5e-3 * k / m, 0};
  for (int n = 0; n < 20000; ++n) step(s.model, s.state);  // 20 ms, twice the former hold
  EXPECT_NEAR(s.state.diagnostics.max_overlap_fraction, 0.25, 1e-6);
  EXPECT_EQ(s.state.overlap_beyond_steps, 20000u);
  EXPECT_EQ(s.state.work.overlap_excursions, 1u);
  EXPECT_EQ(s.state.work.longest_overlap_excursion, 20000u);
}

TEST(OverlapGuard, AdvanceStopsAtTheSameStepAsStep) {
  Impact a = impact(8.0), b = impact(8.0);
  a.model.guards.overlap_hold = b.model.guards.overlap_hold = 30e-6;
  std::string why_a;
  try {
    advance(a.model, a.state, 2000);
  } catch (const StepFault& e) {
    why_a = e.what();
  }
  const std::string why_b = fault_of(b);
  EXPECT_FALSE(why_a.empty());
  EXPECT_EQ(why_a, why_b);
  EXPECT_EQ(a.state.step, b.state.step);
}

TEST(OverlapGuard, AResumedRunStopsAtTheStepOfTheStraightRun) {
  Impact s = impact(8.0);
  s.model.guards.overlap_hold = 30e-6;
  while (s.state.overlap_beyond_steps < 10) step(s.model, s.state);
  const std::string file =
      (std::filesystem::temp_directory_path() / ("blendem_guard_" + std::to_string(::getpid()) + ".bin")).string();
  write_checkpoint(file, s.state, 7);
  Impact again = impact(8.0);
  again.model.guards.overlap_hold = 30e-6;
  again.state = State{};
  read_checkpoint(file, 7, "", again.state);
  std::filesystem::remove(file);
  EXPECT_EQ(again.state.overlap_beyond_steps, 10u);
  resume(again.model, again.state);
  const std::string straight = fault_of(s), resumed = fault_of(again);
  EXPECT_FALSE(straight.empty());
  EXPECT_EQ(resumed, straight);
  EXPECT_EQ(again.state.step, s.state.step);
}

}  // namespace
}  // namespace blendem
