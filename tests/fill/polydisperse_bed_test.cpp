// A bed of a 1:2 binary mixture (a sieve table with an empty middle class),
// from a case file through placement: every bead placed with its own size
// and mass, and at rest the box carries the bed's whole weight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blendem/io/case_file.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

const char* kCase = R"(
name = "binary_bed"
[material]
restitution = 0.3
wall_restitution = 0.3
[particles]
count = 1000
region_min = ["1.5 mm", "1.5 mm", "1.5 mm"]
region_max = ["18.5 mm", "60 mm", "18.5 mm"]
[particles.size]
distribution = "sieve"
edges = ["1 mm", "1.2 mm", "2 mm", "2.4 mm"]
mass_fractions = [0.4, 0, 0.6]
[[body]]
name = "box"
container = true
  [[body.shape]]
  type = "box_interior"
  min = [0, 0, 0]
  max = ["20 mm", "70 mm", "20 mm"]
)";

TEST(PolydisperseBed, PlacedWithItsSizesAndCarriedByTheBox) {
  Case c = load_case_text(kCase, "binary_bed.toml", {"", ""});
  const std::vector<double> diameters = bead_diameters(c.particles);
  ASSERT_EQ(diameters.size(), 1000u);
  State state = place_particles(c.model, c.particles);
  const ParticleStore& p = state.particles;
  ASSERT_EQ(p.size(), 1000u);
  double weight = 0;
  std::size_t small = 0, large = 0;
  const double density = c.model.materials.materials[0].density;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = 2 * p.radius[i];
    EXPECT_DOUBLE_EQ(d, diameters[i]);
    EXPECT_NEAR(1 / p.inv_mass[i], density * M_PI * d * d * d / 6, 1e-12 / p.inv_mass[i]);
    small += d < 1.2e-3, large += d >= 2e-3;
    weight += 9.81 / p.inv_mass[i];
  }
  EXPECT_EQ(small + large, 1000u);
  // The lattice is for the largest bead: nothing overlaps at the start.
  initialize(c.model, state);
  EXPECT_EQ(state.diagnostics.max_overlap_fraction, 0.0);
  double max_speed = 1;
  while (state.time < 2 && !(state.time > 0.2 && max_speed < 1e-3)) {
    step(c.model, state);
    max_speed = state.diagnostics.max_speed;
  }
  EXPECT_LT(max_speed, 1e-3) << "not at rest after " << state.time << " s";
  // The load averaged over 20 ms: a bed at rest still rings at its contacts'
  // frequency (√(k/m) ≈ 2·10⁴ s⁻¹ for the small beads), which moves the load of
  // a single step by a percent with speeds of a mm/s.
  Vec3 load;
  const int steps = 2000;
  for (int k = 0; k < steps; ++k) {
    step(c.model, state);
    load += (1.0 / steps) * state.loads[0].force;
  }
  EXPECT_NEAR(-load.y, weight, 0.005 * weight);
  EXPECT_LT(std::fabs(load.x), 0.005 * weight);
  EXPECT_LT(std::fabs(load.z), 0.005 * weight);
}

}  // namespace
}  // namespace blendem
