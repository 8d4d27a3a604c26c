// A checkpoint read back gives the neighbor list the layout its build gave it
// (each row in the same lane, each slice the same touch width), so that the
// resumed steps sum every particle's contacts in the same order and end
// bitwise where the uninterrupted steps end, wherever the list is in its life.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "blendem/fill/lattice.hpp"
#include "blendem/io/checkpoint.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

namespace fs = std::filesystem;

// A bed in a box under a turning paddle (the walls culled by their budgets):
// contacts between beads and with the box, and rebuilds.
Model stirred_box(RollingModel rolling = RollingModel::none) {
  Material mat = test::table1_material();
  mat.rolling_friction = mat.wall_rolling_friction = 0.1;
  const Vec3 lo{0, 0, 0}, hi{0.02, 0.04, 0.02};
  Model model = test::model_with(mat, lo, hi);
  model.materials.rolling = rolling;
  test::add_box(model, lo, hi, 0.9, 0.3);
  const unsigned paddle =
      add_body(model, "paddle", {capsule({0.01, 0.034, 0.002}, {0.01, 0.034, 0.018}, 0.002)}, lo, hi);
  model.bodies[paddle].motion = {true, {0.01, 0.034, 0.01}, {0, 0, 1}, 20.0, 0.01, 0};
  model.build_contact_laws();
  return model;
}

void expect_bitwise_resumes(RollingModel rolling) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  const Model model = stirred_box(rolling);
  State state;
  // Packed a little closer than a diameter, so that most neighbors touch at once.
  LatticeSpec lattice{{0.0008, 0.0008, 0.0008}, {0.0192, 0.039, 0.0192}, 1.52e-3, 0.05e-3, 3000, 9};
  add_particles(state.particles, model.materials, 0, lattice_positions(lattice));
  initialize(model, state);
  const fs::path file = fs::temp_directory_path() / ("blendem_resume_" + std::to_string(::getpid()) + ".bin");
  int compared = 0;
  // Several moments of the bed, each some steps after a build: the rows'
  // touching pairs at the build decide their lanes, and by then many rows of
  // equal length differ in them.
  for (int moment = 0; moment < 4; ++moment) {
    advance(model, state, 500);
    const NeighborList& list = state.neighbors;
    write_checkpoint(file.string(), state, 42);
    State again;
    read_checkpoint(file.string(), 42, "", again);
    resume(model, again);
    EXPECT_EQ(again.neighbors.lane_row, list.lane_row) << "moment " << moment;
    EXPECT_EQ(again.neighbors.touch_width, list.touch_width) << "moment " << moment;
    EXPECT_EQ(again.neighbors.slice_start, list.slice_start) << "moment " << moment;
    State straight = state;
    advance(model, straight, 300);
    advance(model, again, 300);
    EXPECT_TRUE(test::same_bits(straight.particles, again.particles)) << "moment " << moment;
    EXPECT_EQ(straight.neighbors.springs, again.neighbors.springs) << "moment " << moment;
    ++compared;
  }
  if (rolling == RollingModel::epsd) {  // the rolling springs were there to carry, in the list and the wall slots
    std::size_t live = 0, wall_live = 0;
    for (std::size_t e = 0; e < state.neighbors.neighbors.size(); ++e)
      live += norm2(state.neighbors.rolling_spring(e)) != 0;
    for (std::size_t i = 0; i < state.particles.size(); ++i)
      for (const Vec3& m : state.particles.wall_rolling_of(i).spring) wall_live += norm2(m) != 0;
    EXPECT_GT(live, 1000u);
    EXPECT_GT(wall_live, 50u);
  }
  fs::remove(file);
  omp_set_num_threads(saved);
  EXPECT_EQ(compared, 4);
  EXPECT_GT(state.diagnostics.contacts, 1000u) << "the bed should be in contact";
  EXPECT_GT(state.rebuilds, 3u);
}

TEST(CheckpointResume, TheListIsLaidOutAsItsBuildLaidItAndTheStepsThatFollowAreBitwiseTheSame) {
  expect_bitwise_resumes(RollingModel::none);
}

// With EPSD the checkpoint carries the rolling springs of the list and the wall slots (format 4).
TEST(CheckpointResume, TheEpsdRollingSpringsResumeBitwise) { expect_bitwise_resumes(RollingModel::epsd); }

}  // namespace
}  // namespace blendem
