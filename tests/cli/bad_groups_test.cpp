// Bad input of a case of several materials and bead groups ([[material]],
// [[interaction]], [[particles]], [placement], walls naming a material):
// one located line and exit 2 through the real command line.
#include "bad_case_fixture.hpp"

namespace {

using namespace bad_input;

const std::string kGroups = R"(name = "groups"
[simulation]
time_step = "1e-5 s"
duration = "1 ms"

[contact]
contact_law = "hertz_mindlin"

[[material]]
name = "glass"
density = "2500 kg/m3"
youngs_modulus = "5 MPa"

[[material]]
name = "steel"
density = "7800 kg/m3"
youngs_modulus = "20 MPa"
poisson_ratio = 0.3

[[interaction]]
materials = ["glass", "steel"]
restitution = 0.5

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

[[body]]
name = "box"
container = true
material = "steel"
  [[body.shape]]
  type = "box_interior"
  min = [0, 0, 0]
  max = [0.03, 0.06, 0.03]
)";

// kGroups with the first `from` replaced by `to`.
std::string groups(const std::string& from, const std::string& to) {
  std::string text = kGroups;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST_F(BadCase, GroupsCaseIsValid) { EXPECT_EQ(check(kGroups).code, 0); }

TEST_F(BadCase, GroupOfAnUnknownMaterial) {
  const Outcome o = check(groups("material = \"glass\"\ncount", "material = \"galss\"\ncount"));
  expect_located(o, "particles[0].material");
  EXPECT_NE(o.err.find("'glass', 'steel'"), std::string::npos) << o.err;
}
TEST_F(BadCase, WallOfAnUnknownMaterial) {
  expect_located(check(groups("container = true\nmaterial = \"steel\"", "container = true\nmaterial = \"iron\"")),
                 "body[0].material");
}
TEST_F(BadCase, InteractionOfAnUnknownMaterial) {
  expect_located(check(groups("materials = [\"glass\", \"steel\"]", "materials = [\"glass\", \"brass\"]")),
                 "interaction[0].materials");
}
TEST_F(BadCase, InteractionOfOneMaterialOrGivenTwice) {
  expect_located(check(groups("materials = [\"glass\", \"steel\"]", "materials = [\"glass\"]")),
                 "interaction[0].materials");
  expect_located(check(groups("[placement]", "[[interaction]]\nmaterials = [\"steel\", \"glass\"]\nfriction = 0.2\n\n"
                                             "[placement]")),
                 "interaction[1].materials");
  expect_located(check(groups("restitution = 0.5\n", "")), "interaction[0]");
  expect_located(check(groups("restitution = 0.5\n", "restitution = 1.5\n")), "interaction[0].restitution");
}
TEST_F(BadCase, MaterialNamedTwiceOrWithoutAName) {
  expect_located(check(groups("name = \"steel\"", "name = \"glass\"")), "material[1].name");
  expect_located(check(groups("name = \"steel\"\n", "")), "material[1]");
}
TEST_F(BadCase, PoissonRatioAndYoungsModulusOfAMaterial) {
  expect_located(check(groups("poisson_ratio = 0.3", "poisson_ratio = 0.5")), "material[1].poisson_ratio");
  expect_located(check(groups("youngs_modulus = \"20 MPa\"", "youngs_modulus = \"-20 MPa\"")),
                 "material[1].youngs_modulus");
}
TEST_F(BadCase, LawKeysBelongToContact) {
  expect_located(check(groups("name = \"steel\"", "name = \"steel\"\ncontact_law = \"linear\"")),
                 "material[1].contact_law");
  expect_located(check(groups("density = \"7800 kg/m3\"", "density = \"7800 kg/m3\"\nstiffness = \"1000 N/m\"")),
                 "material[1].stiffness");
  expect_located(check(groups("density = \"7800 kg/m3\"", "density = \"7800 kg/m3\"\ndiameter = \"3 mm\"")),
                 "material[1].diameter");
}
TEST_F(BadCase, GroupCountMassOrFraction) {
  expect_located(check(groups("count = 300\n", "")), "particles[0]");
  expect_located(check(groups("count = 300\n", "count = 300\nmass = \"1 g\"\n")), "particles[0]");
  expect_located(check(groups("mass = \"0.02 kg\"", "mass = \"1 mg\"")), "particles[1].mass");
  expect_located(check(groups("mass = \"0.02 kg\"", "mass_fraction = 0.5")), "particles[1].mass_fraction");
}
TEST_F(BadCase, MassFractionsThatDoNotSumToOne) {
  std::string text = groups("[placement]", "[placement]\ntotal_mass = \"0.05 kg\"");
  text.replace(text.find("count = 300"), 11, "mass_fraction = 0.3");
  text.replace(text.find("mass = \"0.02 kg\""), 16, "mass_fraction = 0.6");
  expect_located(check(text), "particles");
  text.replace(text.find("mass_fraction = 0.6"), 19, "mass_fraction = 0.7");
  EXPECT_EQ(check(text).code, 0);
}
TEST_F(BadCase, GroupSizes) {
  expect_located(check(groups("diameter = \"3 mm\"", "diameter = \"3 mm\"\n[particles.size]\ndistribution = "
                                                     "\"fixed\"\ndiameter = \"3 mm\"")),
                 "particles[1].diameter");
  expect_located(check(groups("diameter = \"3 mm\"", "[particles.size]\ndistribution = \"normal\"\nmean = \"3 mm\"\n"
                                                     "std = \"0.1 mm\"\nmin = \"4 mm\"\nmax = \"5 mm\"")),
                 "particles[1].size");
  expect_located(check(groups("diameter = \"3 mm\"", "diameter = \"3.5 mm\"")), "placement.spacing");
}
TEST_F(BadCase, GroupStarts) {
  expect_located(check(groups("start = \"top\"", "start = \"high_x\"")), "particles[1].start");
  expect_located(check(groups("start = \"top\"", "start = \"above\"")), "particles[1].start");
  expect_located(check(groups("start = \"top\"", "start = \"box\"")), "particles[1].start");
  expect_located(check(groups("start = \"top\"", "region_min = [0, 0, 0]")), "particles[1].region_min");
  expect_located(check(groups("start = \"top\"", "spacing = \"4 mm\"")), "particles[1].spacing");
  const std::string boxes = groups("start = \"bottom\"", "start = \"box\"\nregion_min = [0, 0, 0]\nregion_max = [0.03, 0.03, 0.03]");
  expect_located(check(boxes.substr(0, boxes.find("start = \"top\"")) +
                       "start = \"box\"\nregion_min = [0, 0.02, 0]\nregion_max = [0.03, 0.06, 0.03]" +
                       boxes.substr(boxes.find("start = \"top\"") + 13)),
                 "particles[1].region_min");
  expect_located(check(boxes.substr(0, boxes.find("start = \"top\"")) +
                       "start = \"box\"\nregion_min = [0, 0.03, 0]\nregion_max = [0.03, 0.06, 0.03]\n"
                       "spacing = \"2.9 mm\"" + boxes.substr(boxes.find("start = \"top\"") + 13)),
                 "particles[1].spacing");
  expect_located(check(groups("name = \"large\"", "name = \"small\"")), "particles[1].name");
  expect_located(check(groups("name = \"large\"", "name = \"a,b\"")), "particles[1].name");
}
TEST_F(BadCase, GroupsAndTheOneMaterialForm) {
  // A [[material]] list with one [particles] table.
  const std::string head = kGroups.substr(0, kGroups.find("[placement]"));
  const std::string walls = kGroups.substr(kGroups.find("[[body]]"));
  expect_located(check(head + "[particles]\ncount = 10\n\n" + walls), "particles");
  expect_located(check(edited("[particles]", "[placement]\nseed = 2\n[particles]")), "placement");
  expect_located(check(edited("container = true", "container = true\nmaterial = \"glass\"")), "body[0].material");
  expect_located(check(groups("[placement]", "[placement]\nfcc = true")), "placement.fcc");
  expect_located(check(groups("name = \"groups\"", "name = \"groups\"\ncoarse_grain = 2")), "coarse_grain");
}

}  // namespace
