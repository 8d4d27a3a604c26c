// The same case twice, and on 1 and 2 threads, gives bitwise identical states:
// every particle's contacts are summed in an order fixed by the list (its own
// row, then the reactions phase by phase) and every reduction runs over fixed
// blocks.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <string>

#include "blendem/fill/lattice.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

// chunk 0: step() by step(); otherwise advance() in calls of `chunk` steps
// (and what is left at the end).
ParticleStore run(int threads, unsigned chunk = 0, StepDiagnostics* diagnostics = nullptr) {
  omp_set_num_threads(threads);
  Material mat = test::table1_material();
  const Vec3 lo{0, 0, 0}, hi{0.02, 0.04, 0.02};
  Model model = test::model_with(mat, lo, hi);
  test::add_box(model, lo, hi, 0.9, 0.3);
  const unsigned paddle = add_body(model, "paddle", {capsule({0.01, 0.004, 0.002}, {0.01, 0.004, 0.018}, 0.002)},
                                   lo, hi);
  model.bodies[paddle].motion = {true, {0.01, 0.01, 0.01}, {0, 0, 1}, 20.0, 0.01, 0};
  model.build_contact_laws();
  State state;
  LatticeSpec lattice{{0.001, 0.008, 0.001}, {0.019, 0.039, 0.019}, 1.7e-3, 0.1e-3, 5000, 9};
  add_particles(state.particles, model.materials, 0, lattice_positions(lattice));
  initialize(model, state);
  constexpr unsigned kSteps = 3000;
  if (chunk == 0)
    for (unsigned s = 0; s < kSteps; ++s) step(model, state);
  else
    for (unsigned s = 0; s < kSteps; s += chunk) advance(model, state, std::min(chunk, kSteps - s));
  EXPECT_EQ(state.step, kSteps);
  EXPECT_GT(state.rebuilds, 3u);
  if (diagnostics) *diagnostics = state.diagnostics;
  return state.particles;
}

TEST(Determinism, SameCaseTwiceAndOnOneAndTwoThreadsIsBitwiseIdentical) {
  const int saved = omp_get_max_threads();
  const ParticleStore one = run(1);
  const ParticleStore two = run(2);
  const ParticleStore two_again = run(2);
  omp_set_num_threads(saved);
  EXPECT_TRUE(test::same_bits(two, two_again));
  EXPECT_TRUE(test::same_bits(one, two));
}

TEST(Determinism, AdvanceInCallsOfManyStepsIsBitwiseStepByStep) {
  // Between the steps of one call both half kicks and the drift are one pass
  // (integrate/kicks.cpp); chunks of 7 leave a rest at the end, chunks of 1 are step().
  const int saved = omp_get_max_threads();
  StepDiagnostics by_step, by_7, by_500;
  const ParticleStore one = run(2, 0, &by_step);
  const ParticleStore seven = run(2, 7, &by_7);
  const ParticleStore five_hundred = run(1, 500, &by_500);
  omp_set_num_threads(saved);
  EXPECT_TRUE(test::same_bits(one, seven));
  EXPECT_TRUE(test::same_bits(one, five_hundred));
  for (const StepDiagnostics* d : {&by_7, &by_500}) {
    EXPECT_EQ(d->contacts, by_step.contacts);
    EXPECT_EQ(d->max_speed, by_step.max_speed);
    EXPECT_EQ(d->max_overlap_fraction, by_step.max_overlap_fraction);
  }
}

// A bed large enough for the pair phase's plan to hand the threads runs of
// several blocks (pair_phase_plan.hpp), its beads pressed together so that every
// bead has contacts from the first step.
ParticleStore pressed_bed(int threads, std::size_t* longest_run) {
  omp_set_num_threads(threads);
  Material mat = test::table1_material();
  const Vec3 lo{0, 0, 0}, hi{0.1, 0.1, 0.1};
  Model model = test::model_with(mat, lo, hi);
  test::add_box(model, lo, hi, 0.9, 0.3);
  model.build_contact_laws();
  State state;
  LatticeSpec lattice{{0.001, 0.001, 0.001}, {0.099, 0.099, 0.099}, 1.49e-3, 0.02e-3, 0, 5};
  add_particles(state.particles, model.materials, 0, lattice_positions(lattice));
  initialize(model, state);
  advance(model, state, 5);
  EXPECT_GT(state.diagnostics.contacts, 2 * state.particles.size());
  *longest_run = 0;
  const std::vector<std::uint32_t>& runs = state.neighbors.run_start;
  for (std::size_t u = 0; u + 1 < runs.size(); ++u)
    *longest_run = std::max<std::size_t>(*longest_run, runs[u + 1] - runs[u]);
  return state.particles;
}

TEST(Determinism, ALargeBedPlannedInRunsOfBlocksIsBitwiseTheSameOnOneAndTwoThreads) {
  const int saved = omp_get_max_threads();
  std::size_t run_one = 0, run_two = 0;
  const ParticleStore one = pressed_bed(1, &run_one);
  const ParticleStore two = pressed_bed(2, &run_two);
  omp_set_num_threads(saved);
  ASSERT_GE(run_one, 2u) << "the plan keeps single blocks: the test does not reach the runs";
  EXPECT_EQ(run_two, run_one);
  EXPECT_TRUE(test::same_bits(one, two));
}

// A bed dropped onto the floor with a speed limit it soon exceeds: advance()
// stops at the same step with the same message as step() by step().
std::string fault_of(unsigned chunk) {
  Material mat = test::table1_material();
  const Vec3 lo{0, 0, 0}, hi{0.02, 0.04, 0.02};
  Model model = test::model_with(mat, lo, hi);
  test::add_box(model, lo, hi, 0.9, 0.3);
  model.guards.max_speed = 0.3;  // m/s: a fall of 4.6 mm
  model.build_contact_laws();
  State state;
  LatticeSpec lattice{{0.001, 0.008, 0.001}, {0.019, 0.039, 0.019}, 1.7e-3, 0.1e-3, 2000, 9};
  add_particles(state.particles, model.materials, 0, lattice_positions(lattice));
  initialize(model, state);
  try {
    for (unsigned s = 0; s < 20000; s += chunk ? chunk : 1) chunk ? advance(model, state, chunk) : step(model, state);
  } catch (const StepFault& e) {
    return e.what();
  }
  return "no fault";
}

TEST(Determinism, AGuardTrippedInsideAdvanceNamesTheSameParticleAtTheSameStep) {
  const std::string by_step = fault_of(0);
  ASSERT_NE(by_step.find("guards.max_speed"), std::string::npos) << by_step;
  EXPECT_EQ(fault_of(1000), by_step);
  EXPECT_EQ(fault_of(3), by_step);
}

}  // namespace
}  // namespace blendem
