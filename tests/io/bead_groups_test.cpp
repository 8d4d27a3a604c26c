// Cases of several materials and bead groups: the pair and wall laws that
// [[material]], [[interaction]] and a wall's material give, the counts that
// mass and mass_fraction give, and where [placement] puts each group.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blendem/contact/damping.hpp"
#include "blendem/io/case_file.hpp"

namespace blendem {
namespace {

const std::string kWalls = R"(
[[body]]
name = "box"
container = true
material = "steel"
  [[body.shape]]
  type = "box_interior"
  min = [0, 0, 0]
  max = [0.03, 0.08, 0.03]
[[body]]
name = "plain"
bounds_min = [0, -0.01, 0]
bounds_max = [0.03, 0, 0.03]
  [[body.shape]]
  type = "half_space"
  point = [0, -0.01, 0]
  normal = [0, 1, 0]
)";

const std::string kHertz = R"(
[contact]
contact_law = "hertz_mindlin"
rolling_resistance = "constant"
[[material]]
name = "glass"
density = "2500 kg/m3"
youngs_modulus = "5 MPa"
restitution = 0.9
friction = 0.3
rolling_friction = 0.05
wall_restitution = 0.7
wall_friction = 0.2
[[material]]
name = "steel"
density = "7800 kg/m3"
youngs_modulus = "20 MPa"
poisson_ratio = 0.3
restitution = 0.6
friction = 0.5
rolling_friction = 0.01
[[interaction]]
materials = ["steel", "glass"]
restitution = 0.5
rolling_friction = 0.02
[placement]
spacing = "3.3 mm"
[[particles]]
name = "small"
material = "glass"
count = 300
diameter = "2 mm"
start = "bottom"
[[particles]]
name = "large"
material = "steel"
mass = "0.02 kg"
diameter = "3 mm"
start = "top"
)";

Case load(const std::string& text) { return load_case_text(text, "groups.toml", {"", ""}); }

double e_star(double e1, double nu1, double e2, double nu2) { return 1 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2); }

TEST(BeadGroups, PairLawsFromMaterialsAndInteractions) {
  const Case c = load(kHertz + kWalls);
  const MaterialTable& t = c.model.materials;
  ASSERT_EQ(t.count(), 2u);
  EXPECT_EQ(t.materials[0].name, "glass");
  EXPECT_DOUBLE_EQ(t.materials[1].diameter, 3e-3);
  // glass–glass: the material's own values.
  const ContactLaw& gg = t.pair(0, 0);
  EXPECT_DOUBLE_EQ(gg.effective_modulus, e_star(5e6, 0.25, 5e6, 0.25));
  EXPECT_DOUBLE_EQ(gg.damping_factor, hertz_damping_factor(0.9));
  EXPECT_DOUBLE_EQ(gg.rolling_friction, 0.05);
  // glass–steel: the interaction's e and μ_r, the mean μ.
  for (const ContactLaw* gs : {&t.pair(0, 1), &t.pair(1, 0)}) {
    EXPECT_DOUBLE_EQ(gs->effective_modulus, e_star(5e6, 0.25, 20e6, 0.3));
    EXPECT_DOUBLE_EQ(gs->damping_factor, hertz_damping_factor(0.5));
    EXPECT_DOUBLE_EQ(gs->friction, 0.4);
    EXPECT_DOUBLE_EQ(gs->rolling_friction, 0.02);
  }
  const ContactLaw& ss = t.pair(1, 1);
  EXPECT_DOUBLE_EQ(ss.damping_factor, hertz_damping_factor(0.6));
  EXPECT_DOUBLE_EQ(ss.friction, 0.5);
  // The steel box: glass beads meet it as glass meets steel beads.
  const ContactLaw& box_glass = c.model.wall(0, 0);
  EXPECT_DOUBLE_EQ(box_glass.effective_modulus, e_star(5e6, 0.25, 20e6, 0.3));
  EXPECT_DOUBLE_EQ(box_glass.damping_factor, hertz_damping_factor(0.5));
  EXPECT_DOUBLE_EQ(box_glass.rolling_friction, 0.02);
  EXPECT_DOUBLE_EQ(c.model.wall(0, 1).damping_factor, hertz_damping_factor(0.6));
  // A wall of no material: each bead material's wall_* values and E, ν.
  const ContactLaw& plain_glass = c.model.wall(1, 0);
  EXPECT_DOUBLE_EQ(plain_glass.damping_factor, hertz_damping_factor(0.7));
  EXPECT_DOUBLE_EQ(plain_glass.friction, 0.2);
  EXPECT_DOUBLE_EQ(plain_glass.effective_modulus, e_star(5e6, 0.25, 5e6, 0.25));
  EXPECT_DOUBLE_EQ(c.model.wall(1, 1).damping_factor, hertz_damping_factor(0.9));  // steel's default wall e
}

TEST(BeadGroups, CountsFromMassAndFractions) {
  const Case c = load(kHertz + kWalls);
  ASSERT_EQ(c.particles.groups.size(), 2u);
  EXPECT_EQ(c.particles.groups[0].count, 300u);
  const double bead = 7800 * M_PI / 6 * 27e-9;
  EXPECT_EQ(c.particles.groups[1].count, static_cast<std::size_t>(std::round(0.02 / bead)));
  EXPECT_EQ(c.particles.count, 300 + c.particles.groups[1].count);
  // The volume-mean diameter of all the beads sets the analysis cells.
  const double n1 = static_cast<double>(c.particles.groups[1].count);
  EXPECT_NEAR(c.bead_diameter, std::cbrt((300 * 8e-9 + n1 * 27e-9) / (300 + n1)), 1e-15);
  // Mass fractions of a total mass.
  std::string text = kHertz;
  text.replace(text.find("count = 300"), 11, "mass_fraction = 0.25");
  text.replace(text.find("mass = \"0.02 kg\""), 16, "mass_fraction = 0.75");
  text.replace(text.find("[placement]"), 11, "[placement]\ntotal_mass = \"0.04 kg\"");
  const Case f = load(text + kWalls);
  EXPECT_EQ(f.particles.groups[0].count,
            static_cast<std::size_t>(std::round(0.01 / (2500 * M_PI / 6 * 8e-9))));
  EXPECT_EQ(f.particles.groups[1].count, static_cast<std::size_t>(std::round(0.03 / bead)));
  // The time step's criterion is the least of the groups': glass's smaller beads.
  EXPECT_DOUBLE_EQ(f.critical_time_step, kRayleighFraction * rayleigh_time(1e-3, 2500, 5e6, 0.25));
}

TEST(BeadGroups, LinearPairsTakeMeanStiffnessAndThePairsMass) {
  const std::string text = R"(
[[material]]
name = "a"
stiffness = "1000 N/m"
[[material]]
name = "b"
stiffness = "3000 N/m"
density = "5000 kg/m3"
restitution = 0.5
[[particles]]
material = "a"
count = 10
[[particles]]
material = "b"
count = 10
diameter = "1 mm"
)";
  const Case c = load(text + kWalls.substr(0, kWalls.find("material = \"steel\"")) +
                      kWalls.substr(kWalls.find("  [[body.shape]]")));
  const MaterialTable& t = c.model.materials;
  const ContactLaw& ab = t.pair(0, 1);
  EXPECT_DOUBLE_EQ(ab.stiffness, 2000);
  EXPECT_DOUBLE_EQ(ab.damping_factor, damping_factor_from_restitution(0.7));
  const double ma = t.materials[0].mass(), mb = t.materials[1].mass();
  EXPECT_DOUBLE_EQ(ab.nominal_damping, damping_factor_from_restitution(0.7) * std::sqrt(ma * mb / (ma + mb) * 2000));
  EXPECT_EQ(c.particles.groups[0].name, "a");
  EXPECT_DOUBLE_EQ(t.materials[0].diameter, 1.5e-3);  // the default diameter
}

std::vector<std::size_t> of_type(const ParticleStore& p, unsigned type) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == type) out.push_back(i);
  return out;
}

TEST(BeadGroups, LayeredGroupsArePlacedApart) {
  const Case c = load(kHertz + kWalls);
  const State s = place_particles(c.model, c.particles);
  const ParticleStore& p = s.particles;
  ASSERT_EQ(p.size(), c.particles.count);
  const std::vector<std::size_t> small = of_type(p, 0), large = of_type(p, 1);
  ASSERT_EQ(small.size(), 300u);
  double small_top = -1, large_bottom = 1;
  for (std::size_t i : small) {
    small_top = std::max(small_top, p.position[i].y);
    EXPECT_DOUBLE_EQ(p.radius[i], 1e-3);
  }
  for (std::size_t i : large) large_bottom = std::min(large_bottom, p.position[i].y);
  EXPECT_LE(small_top, large_bottom);
  for (std::size_t i : large) {
    EXPECT_DOUBLE_EQ(p.radius[i], 1.5e-3);
    EXPECT_NEAR(1 / p.inv_mass[i], 7800 * M_PI / 6 * 27e-9, 1e-15);
  }
  // Side by side along x, and the same seed gives the same beads.
  std::string sides = kHertz;
  sides.replace(sides.find("start = \"bottom\""), 16, "start = \"high_x\"");
  sides.replace(sides.find("start = \"top\""), 13, "start = \"low_x\"");
  const Case cx = load(sides + kWalls);
  const State sx = place_particles(cx.model, cx.particles);
  double small_left = 1, large_right = -1;
  for (std::size_t i : of_type(sx.particles, 0)) small_left = std::min(small_left, sx.particles.position[i].x);
  for (std::size_t i : of_type(sx.particles, 1)) large_right = std::max(large_right, sx.particles.position[i].x);
  EXPECT_LE(large_right, small_left);
  const State again = place_particles(cx.model, cx.particles);
  EXPECT_EQ(again.particles.position, sx.particles.position);
}

// Filling by size class: each group in a box of its own, on its own lattice.
TEST(BeadGroups, BoxGroupsFillTheirBoxesOnLatticesOfTheirOwn) {
  std::string text = kHertz;
  text.replace(text.find("start = \"bottom\""), 16,
               "start = \"box\"\nregion_min = [0, 0, 0]\nregion_max = [0.03, 0.02, 0.03]");
  text.replace(text.find("start = \"top\""), 13,
               "start = \"box\"\nregion_min = [0, 0.02, 0]\nregion_max = [0.03, 0.08, 0.03]\nspacing = \"3.2 mm\"");
  const Case c = load(text + kWalls);
  const State s = place_particles(c.model, c.particles);
  const ParticleStore& p = s.particles;
  const std::vector<std::size_t> small = of_type(p, 0), large = of_type(p, 1);
  ASSERT_EQ(small.size(), 300u);
  // Each bead wholly in its box: the small ones below y = 20 mm, the large above.
  for (std::size_t i : small) EXPECT_LE(p.position[i].y + p.radius[i], 0.02);
  for (std::size_t i : large) EXPECT_GE(p.position[i].y - p.radius[i], 0.02);
  // The small beads on their own lattice (2.2 mm), closer than the large ones' 3.2 mm.
  double nearest = 1;
  for (std::size_t a : small)
    for (std::size_t b : small)
      if (a != b) nearest = std::min(nearest, norm(p.position[a] - p.position[b]));
  EXPECT_LT(nearest, 2.2e-3 + 2 * 0.1e-3 + 1e-9);
  EXPECT_GT(nearest, 2e-3);
  // 300 beads at 2.2 mm fill the bottom of a 30 mm box in under three layers.
  double top = 0;
  for (std::size_t i : small) top = std::max(top, p.position[i].y);
  EXPECT_LT(top, 3 * 2.2e-3 + 1e-3 + 0.1e-3);
}

TEST(BeadGroups, ARandomTracerSpreadsThroughALayeredBed) {
  std::string text = kHertz;
  const std::string large = "[[particles]]\nname = \"large\"";
  text.replace(text.find(large), large.size(),
               "[[particles]]\nname = \"tracer\"\nmaterial = \"glass\"\ncount = 100\ndiameter = \"2 mm\"\n"
               "start = \"random\"\n[[particles]]\nname = \"large\"");
  const Case c = load(text + kWalls);
  const State s = place_particles(c.model, c.particles);
  const ParticleStore& p = s.particles;
  double mean_all = 0, mean_tracer = 0, lo = 1, hi = -1;
  for (std::size_t i = 0; i < p.size(); ++i) mean_all += p.position[i].y / p.size();
  const std::vector<std::size_t> tracer = of_type(p, 1);
  ASSERT_EQ(tracer.size(), 100u);
  for (std::size_t i : tracer) {
    mean_tracer += p.position[i].y / 100;
    lo = std::min(lo, p.position[i].y);
    hi = std::max(hi, p.position[i].y);
  }
  // Spread over the bed: its mean height within 4 standard errors of the bed's.
  double var = 0;
  for (std::size_t i = 0; i < p.size(); ++i) var += std::pow(p.position[i].y - mean_all, 2) / p.size();
  EXPECT_NEAR(mean_tracer, mean_all, 4 * std::sqrt(var / 100));
  EXPECT_LT(lo, mean_all - std::sqrt(var));
  EXPECT_GT(hi, mean_all + std::sqrt(var));
}

}  // namespace
}  // namespace blendem

namespace blendem {
namespace {

// The default mixer leaves 1 mm between the ribbons' ends and the end walls:
// 1.5 mm beads are wider, a 100 mm pitch's 11 mm gap is not; `run` warns of
// each gap narrower than the largest bead, by name.
TEST(BeadGroups, AMixerGapNarrowerThanTheLargestBeadIsNamed) {
  CaseLoadOptions options;
  options.bake = false;
  const std::string groups = "[[particles]]\ncount = 10\ndiameter = \"1.5 mm\"\n[[particles]]\nname = \"big\"\n"
                             "count = 10\ndiameter = \"6 mm\"\n";
  const Case c = load_case_text(groups + "[mixer]\ntype = \"ribbon_mixer\"\n", "mixer.toml", options);
  const std::vector<std::string> warnings = case_warnings(c);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("'ribbon ends to the end walls' is 1 mm, narrower than the largest bead (6 mm)"),
            std::string::npos)
      << warnings[0];
  const Case wide = load_case_text(groups.substr(0, groups.find("[[particles]]\nname")) +
                                       "[mixer]\ntype = \"ribbon_mixer\"\npitch = \"100 mm\"\n",
                                   "mixer.toml", options);
  EXPECT_TRUE(case_warnings(wide).empty());
}

// [particles] on an fcc lattice with the default jitter (0.05·d at 1.1·d):
// 2√2·0.05·d exceeds the 0.1·d gap, the sites can close by 4% of d.
TEST(BeadGroups, AnFccJitterThatLetsBeadsOverlapIsNamed) {
  CaseLoadOptions options;
  options.bake = false;
  const std::string box = "[[body]]\ncontainer = true\n  [[body.shape]]\n  type = \"box_interior\"\n  min = [0, 0, 0]\n"
                          "  max = [0.02, 0.02, 0.02]\n";
  const Case fcc = load_case_text("[particles]\ncount = 10\nlattice = \"fcc\"\n" + box, "fcc.toml", options);
  const std::vector<std::string> warnings = case_warnings(fcc);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("overlap by up to 4.14% of d"), std::string::npos) << warnings[0];
  const Case small = load_case_text("[particles]\ncount = 10\nlattice = \"fcc\"\njitter = \"0.05 mm\"\n" + box,
                                    "fcc.toml", options);
  EXPECT_TRUE(case_warnings(small).empty());
  EXPECT_TRUE(case_warnings(load_case_text("[particles]\ncount = 10\n" + box, "cubic.toml", options)).empty());
}

}  // namespace
}  // namespace blendem
