// Skipping the walls a bead cannot reach (neighbor.wall_cull) changes nothing:
// the ribbon mixer (two meshed bodies, one turning) and a box with a turning
// paddle (analytic shapes) give bitwise the same states with and without it,
// while most bead–body tests are skipped.
#include <gtest/gtest.h>

#include <cstring>

#include "blendem/fill/placement.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/case_file.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

// The particles' kinematics and forces, and their wall slots, bit for bit.
bool bitwise_equal(const ParticleStore& a, const ParticleStore& b) {
  bool slots = a.size() == b.size();
  for (std::size_t i = 0; slots && i < a.size(); ++i) {
    const WallSlots sa = a.wall_slots_of(i), sb = b.wall_slots_of(i);
    slots = std::memcmp(sa.shape, sb.shape, sizeof(sa.shape)) == 0 &&
            std::memcmp(sa.spring, sb.spring, sizeof(sa.spring)) == 0;
  }
  return slots && test::same_bits(a, b);
}

struct Outcome {
  ParticleStore particles;
  std::uint64_t culled = 0, wall_contacts = 0;
  std::vector<BodyLoad> loads;
};

Outcome run(const std::string& text, bool cull, int steps) {
  CaseLoadOptions options;
  options.cache_dir = BLENDEM_TEST_CACHE;
  Case c = load_case_text(text, "cull.toml", options);
  c.model.neighbor.wall_cull = cull;
  State state = place_particles(c.model, c.particles);
  initialize(c.model, state);
  Outcome out;
  for (int s = 0; s < steps; ++s) {
    step(c.model, state);
    out.culled += state.diagnostics.culled_wall_tests;
    out.wall_contacts += state.diagnostics.wall_contacts;
  }
  out.particles = state.particles;
  out.loads = state.loads;
  return out;
}

void expect_same(const std::string& text, int steps, std::size_t beads, std::size_t bodies) {
  const Outcome on = run(text, true, steps), off = run(text, false, steps);
  EXPECT_TRUE(bitwise_equal(on.particles, off.particles));
  ASSERT_EQ(on.loads.size(), off.loads.size());
  for (std::size_t k = 0; k < on.loads.size(); ++k) {
    EXPECT_EQ(on.loads[k].torque, off.loads[k].torque);
    EXPECT_EQ(on.loads[k].power, off.loads[k].power);
  }
  EXPECT_EQ(off.culled, 0u);
  EXPECT_EQ(on.wall_contacts, off.wall_contacts);
  EXPECT_GT(on.wall_contacts, 0u) << "the beads must touch the walls for the test to mean anything";
  const double tests = static_cast<double>(steps) * beads * bodies;
  std::printf("culled %.1f%% of the bead–body tests\n", 100 * on.culled / tests);
  EXPECT_GT(on.culled, 0.3 * tests);
}

TEST(WallCull, RibbonMixerIsBitwiseUnchanged) {
  // 4 mm beads falling into the trough while the blade turns fast, so that
  // beads meet the blade, the casing, and the blade's motion bound matters.
  expect_same(R"(
[material]
diameter = "4 mm"
[simulation]
time_step = "5e-5 s"
[mixer]
type = "ribbon_mixer"
pitch = "100 mm"
speed = "120 rpm"
[particles]
count = 3000
lattice = "fcc"
spacing = "4.4 mm"
jitter = "0.1 mm"
)",
              800, 3000, 2);
}

TEST(WallCull, PaddleInABoxIsBitwiseUnchanged) {
  expect_same(R"(
[particles]
count = 2000
region_min = ["1 mm", "1 mm", "1 mm"]
region_max = ["24 mm", "40 mm", "24 mm"]
spacing = "1.7 mm"
[[body]]
name = "box"
container = true
  [[body.shape]]
  type = "box_interior"
  min = [0, 0, 0]
  max = ["25 mm", "50 mm", "25 mm"]
[[body]]
name = "paddle"
  [[body.shape]]
  type = "capsule"
  a = ["4 mm", "4 mm", "12.5 mm"]
  b = ["21 mm", "4 mm", "12.5 mm"]
  radius = "1.5 mm"
  [body.rotation]
  axis_point = ["12.5 mm", "4 mm", "12.5 mm"]
  axis = [0, 1, 0]
  speed = "300 rpm"
)",
              2000, 2000, 2);
}

}  // namespace
}  // namespace blendem
