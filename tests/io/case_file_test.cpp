#include "blendem/io/case_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "blendem/contact/damping.hpp"
#include "blendem/core/constants.hpp"
#include "blendem/core/input_error.hpp"

namespace blendem {
namespace {

std::string write_case(const std::string& text) {
  // One name per process: ctest -j runs the tests of this file side by side.
  const auto path =
      std::filesystem::temp_directory_path() / ("blendem_case_test_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(CaseFile, ReferenceCaseGivesTheDocumentedValuesInSI) {
  const Case c = load_case(BLENDEM_SOURCE_DIR "/cases/reference.toml");
  const Model& m = c.model;
  EXPECT_EQ(c.name, "reference");
  EXPECT_DOUBLE_EQ(m.materials.materials[0].diameter, 1.5e-3);
  EXPECT_DOUBLE_EQ(m.time_step, 1e-5);
  EXPECT_DOUBLE_EQ(c.duration, 0.01);
  EXPECT_EQ(c.particles.count, 500u);
  ASSERT_EQ(m.bodies.size(), 2u);
  EXPECT_EQ(m.bodies[0].shape_count, 6u);  // a box is six planes
  EXPECT_TRUE(m.bodies[0].is_container);
  EXPECT_TRUE(m.bodies[1].motion.enabled);
  EXPECT_DOUBLE_EQ(m.bodies[1].motion.speed, 30 * 2 * kPi / 60);
  EXPECT_DOUBLE_EQ(m.bodies[1].motion.ramp_time, 0.005);
  EXPECT_NEAR(c.critical_time_step, 4.18e-5, 0.01e-5);
  EXPECT_DOUBLE_EQ(m.materials.pair_law[0].damping_factor, damping_factor_from_restitution(0.9));
}

TEST(CaseFile, DefaultsAreTable1) {
  const Case c = load_case(write_case(R"(
[particles]
count = 10
region_min = [0.001, 0.001, 0.001]
region_max = [0.01, 0.01, 0.01]
[[body]]
  [[body.shape]]
  type = "box_interior"
  min = [0, 0, 0]
  max = [0.011, 0.011, 0.011]
)"));
  const Material& mat = c.model.materials.materials[0];
  EXPECT_DOUBLE_EQ(mat.diameter, 1.5e-3);
  EXPECT_DOUBLE_EQ(mat.density, 2500);
  EXPECT_DOUBLE_EQ(mat.stiffness, 1000);
  EXPECT_DOUBLE_EQ(mat.restitution, 0.9);
  EXPECT_DOUBLE_EQ(mat.friction, 0.3);
  EXPECT_DOUBLE_EQ(c.model.time_step, 1e-5);
  EXPECT_DOUBLE_EQ(c.model.gravity.y, -9.81);
  EXPECT_EQ(c.model.materials.damping_mass, DampingMass::effective);
  EXPECT_TRUE(c.model.materials.clamp_normal);
  EXPECT_DOUBLE_EQ(c.model.bodies[0].friction, 0.3);
}

TEST(CaseFile, UnboundedBodyNeedsBounds) {
  try {
    load_case(write_case(R"(
[particles]
count = 1
[[body]]
  [[body.shape]]
  type = "half_space"
  point = [0, 0, 0]
  normal = [0, 1, 0]
)"));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bounds_min"), std::string::npos) << e.what();
  }
}

// A case stays in terms of its original beads; the model gets the coarse ones
// (docs/COARSE_GRAIN.md), and the analysis keeps the original cell volume.
// reference.toml: the mixer's walls default to the material's wall law (they
// once took the built-in 0.9 and 0.3 whatever the material said).
TEST(CaseFile, MixerWallsTakeTheMaterialsWallLawUnlessTheMixerGivesOne) {
  const std::string material = "[material]\nwall_restitution = 0.7\nwall_friction = 0.2\n[particles]\ncount = 10\n";
  CaseLoadOptions options;
  options.bake = false;
  const Case c = load_case_text(material + "[mixer]\ntype = \"ribbon_mixer\"\n", "mixer.toml", options);
  ASSERT_EQ(c.model.bodies.size(), 2u);
  for (const Body& b : c.model.bodies) {
    EXPECT_DOUBLE_EQ(b.restitution, 0.7) << b.name;
    EXPECT_DOUBLE_EQ(b.friction, 0.2) << b.name;
  }
  const Case own = load_case_text(material + "[mixer]\ntype = \"ribbon_mixer\"\nwall_friction = 0.4\n", "mixer.toml",
                                  options);
  for (const Body& b : own.model.bodies) {
    EXPECT_DOUBLE_EQ(b.restitution, 0.7) << b.name;
    EXPECT_DOUBLE_EQ(b.friction, 0.4) << b.name;
  }
}

// The mixer's blade as its parts: the shaft, a rod for each end and half turn
// of each ribbon, and a ribbons grid for each half of the shaft, the rods and
// grids bounded; and a rod as a case's own shape, one of no length refused.
TEST(CaseFile, TheMixersBladeIsMadeOfItsParts) {
  CaseLoadOptions options;
  options.bake = false;
  const Case c = load_case_text("[particles]\ncount = 10\n[mixer]\ntype = \"ribbon_mixer\"\n", "mixer.toml", options);
  ASSERT_EQ(c.model.bodies.size(), 2u);
  const Body& blade = c.model.bodies[1];
  ASSERT_EQ(blade.name, "blade");
  ASSERT_EQ(blade.shape_count, 1u + 12u + 2u);  // SPEC §4: 4 ribbons of one turn, rods at 0, π and 2π
  const Shape* s = c.model.shapes.data() + blade.first_shape;
  EXPECT_EQ(s[0].kind, ShapeKind::cylinder_exterior);
  EXPECT_DOUBLE_EQ(s[0].radius, 0.005);
  for (int k = 1; k <= 12; ++k) {
    EXPECT_EQ(s[k].kind, ShapeKind::rod);
    EXPECT_TRUE(s[k].bounded);
    EXPECT_DOUBLE_EQ(s[k].radius, 0.003);
  }
  for (int k = 13; k <= 14; ++k) {
    EXPECT_EQ(s[k].kind, ShapeKind::grid);
    EXPECT_TRUE(s[k].bounded);
  }
  EXPECT_LT(s[13].hi.z, 0.13);  // the lower half's ribbons
  EXPECT_GT(s[14].lo.z, 0.12);
  EXPECT_GT(c.body_meshes[1].faces.size(), 0u);  // the whole blade's look

  auto with_b = [](const std::string& b) {
    return "[particles]\ncount = 1\n[[body]]\n  [[body.shape]]\n  type = \"rod\"\n  a = [0, 0, 0]\n  b = " + b +
           "\n  radius = \"1 mm\"\n";
  };
  const Case r = load_case_text(with_b("[0.01, 0, 0]"), "rod.toml", options);
  EXPECT_EQ(r.model.shapes[0].kind, ShapeKind::rod);
  try {
    load_case_text(with_b("[0, 0, 0]"), "rod.toml", options);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rod.toml:7: body[0].shape[0].b"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must differ from a"), std::string::npos) << e.what();
  }
}

TEST(CaseFile, CoarseGrainTurnsTheOriginalBeadsIntoCoarseOnes) {
  const std::string text = R"(
coarse_grain = 2
[material]
diameter = "1.5 mm"
[particles]
count = 8000
spacing = "1.65 mm"
jitter = "0.05 mm"
[neighbor]
skin = "0.2 mm"
[fill]
bed = "settled.bin"
[[body]]
container = true
  [[body.shape]]
  type = "box_interior"
  min = [0, 0, 0]
  max = [0.05, 0.05, 0.05]
)";
  const Case c = load_case(write_case(text));
  const Material& mat = c.model.materials.materials[0];
  EXPECT_DOUBLE_EQ(c.coarse_grain, 2);
  EXPECT_EQ(c.original_count, 8000u);
  EXPECT_EQ(c.particles.count, 1000u);
  EXPECT_DOUBLE_EQ(c.original_material.diameter, 1.5e-3);
  EXPECT_DOUBLE_EQ(mat.diameter, 3e-3);
  EXPECT_DOUBLE_EQ(mat.stiffness, 8000);
  EXPECT_DOUBLE_EQ(mat.restitution, 0.9);
  EXPECT_NEAR(c.particles.spacing, 3.3e-3, 1e-15);
  EXPECT_NEAR(c.particles.jitter, 0.1e-3, 1e-15);
  EXPECT_NEAR(c.model.neighbor.skin, 0.4e-3, 1e-15);
  EXPECT_NEAR(c.critical_time_step, 4.18e-5, 0.01e-5);  // the original beads' criterion
  EXPECT_DOUBLE_EQ(c.analysis.reference_diameter, 1.5e-3);
  EXPECT_DOUBLE_EQ(c.analysis.surface.depth, 4.5e-3);  // 3 original d ≥ one coarse d
  EXPECT_EQ(std::filesystem::path(c.fill_bed).filename(), "settled.bin");

  for (const char* bad : {"coarse_grain = 0.5", "coarse_grain = \"two\"", "coarse_grain = 50"}) {
    std::string t = text;
    t.replace(t.find("coarse_grain = 2"), 16, bad);
    try {
      load_case(write_case(t));
      FAIL() << bad << ": expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("coarse_grain"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace blendem

namespace blendem {
namespace {

// [particles.size]: the material's diameter is the volume-mean one, the time
// step is judged on the smallest bead, the lattice on the largest, and each
// bead's diameter is drawn.
TEST(CaseFile, SizeDistributionSetsTheExtremesWhereEachMatters) {
  const Case c = load_case(write_case(R"(
[particles]
count = 50
region_min = [0.001, 0.001, 0.001]
region_max = [0.019, 0.03, 0.019]
[particles.size]
distribution = "sieve"
edges = ["1 mm", "1.2 mm", "2 mm", "2.4 mm"]
mass_fractions = [0.4, 0, 0.6]
[[body]]
container = true
  [[body.shape]]
  type = "box_interior"
  min = [0, 0, 0]
  max = [0.02, 0.04, 0.02]
)"));
  const Material& m = c.model.materials.materials[0];
  // n_k ∝ w_k / mean d³, d uniform within the class.
  const auto cube = [](double a, double b) { return (std::pow(b, 4) - std::pow(a, 4)) / (4 * (b - a)); };
  const double n0 = 0.4 / cube(1e-3, 1.2e-3), n2 = 0.6 / cube(2e-3, 2.4e-3);
  const double dv = std::cbrt((n0 * cube(1e-3, 1.2e-3) + n2 * cube(2e-3, 2.4e-3)) / (n0 + n2));
  EXPECT_NEAR(m.diameter, dv, 1e-12);
  Material smallest = m;
  smallest.diameter = 1e-3;
  EXPECT_DOUBLE_EQ(c.critical_time_step, critical_time_step(smallest.mass(), m.stiffness));
  EXPECT_DOUBLE_EQ(c.particles.spacing, 1.1 * 2.4e-3);
  const std::vector<double> diameters = bead_diameters(c.particles);
  ASSERT_EQ(diameters.size(), 50u);
  for (double d : diameters) EXPECT_TRUE((d >= 1e-3 && d < 1.2e-3) || (d >= 2e-3 && d < 2.4e-3)) << d;
  EXPECT_EQ(c.analysis.reference_diameter, m.diameter);
}

}  // namespace
}  // namespace blendem
