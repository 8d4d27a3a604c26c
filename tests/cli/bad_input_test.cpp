// Bad input through the real command line: each must give one line naming the
// problem (file, line and key where there is one) and exit code 2, and must not
// touch earlier results.
#include <array>

#include "bad_case_fixture.hpp"

namespace {

using namespace bad_input;

TEST_F(BadCase, ReferenceCaseIsValid) { EXPECT_EQ(check(reference_text()).code, 0); }

TEST_F(BadCase, UnknownKeyIsATypo) { expect_located(check(edited("diameter =", "diamter =")), "material.diamter"); }
TEST_F(BadCase, UnknownSection) { expect_located(check(edited("[guards]", "[gaurds]")), "gaurds"); }
TEST_F(BadCase, HardOverlapBelowTheHeldOne) {
  expect_located(check(edited("hard_overlap = 0.5", "hard_overlap = 0.1")), "guards.hard_overlap");
}
TEST_F(BadCase, OverlapHoldIsATime) {
  expect_located(check(edited("overlap_hold = \"none\"", "overlap_hold = \"10 mm\"")), "guards.overlap_hold");
  expect_located(check(edited("overlap_hold = \"none\"", "overlap_hold = \"-1 ms\"")), "guards.overlap_hold");
  expect_located(check(edited("overlap_hold = \"none\"", "overlap_hold = \"never\"")), "guards.overlap_hold");
}
TEST_F(BadCase, WrongType) { expect_located(check(edited("count = 500", "count = \"many\"")), "particles.count"); }
TEST_F(BadCase, UnitOfWrongDimension) {
  const Outcome o = check(edited("diameter = \"1.5 mm\"", "diameter = \"1.5 s\""));
  expect_located(o, "material.diameter");
  EXPECT_NE(o.err.find("wrong dimension"), std::string::npos);
}
TEST_F(BadCase, UnknownUnit) { expect_located(check(edited("density = \"2500 kg/m3\"", "density = \"2500 kg/furlong\"")), "material.density"); }
TEST_F(BadCase, NegativeDiameter) { expect_located(check(edited("diameter = \"1.5 mm\"", "diameter = \"-1.5 mm\"")), "material.diameter"); }
TEST_F(BadCase, RestitutionAboveOne) { expect_located(check(edited("restitution = 0.9", "restitution = 1.2")), "material.restitution"); }
TEST_F(BadCase, RestitutionZero) { expect_located(check(edited("restitution = 0.9", "restitution = 0")), "material.restitution"); }
TEST_F(BadCase, NegativeFriction) { expect_located(check(edited("friction = 0.3", "friction = -0.1")), "material.friction"); }
TEST_F(BadCase, NoParticles) { expect_located(check(edited("count = 500", "count = 0")), "particles.count"); }
TEST_F(BadCase, HugeCount) { expect_located(check(edited("count = 500", "count = 999999999999")), "particles.count"); }
TEST_F(BadCase, NaNValue) { expect_located(check(edited("density = \"2500 kg/m3\"", "density = nan")), "material.density"); }
TEST_F(BadCase, TimeStepAboveCriterion) {
  const Outcome o = check(edited("time_step = \"1e-5 s\"", "time_step = \"1e-4 s\""));
  expect_located(o, "simulation.time_step");
  EXPECT_NE(o.err.find("Eq. 15"), std::string::npos);
}
TEST_F(BadCase, TimeStepAboveCriterionAllowedWhenTheCaseSaysSo) {
  std::string text = edited("time_step = \"1e-5 s\"", "time_step = \"5e-5 s\"");
  text.replace(text.find("allow_large_time_step = false"), 29, "allow_large_time_step = true");
  EXPECT_EQ(check(text).code, 0);
}
// The reference case with the Hertz–Mindlin law (5 MPa: its Rayleigh criterion
// admits the reference time step) and `extra` lines in [material].
std::string hertz_case(const std::string& extra = "", bool keep_damping_mass = false) {
  std::string text = edited("stiffness = \"1000 N/m\"", "youngs_modulus = \"5 MPa\"\n" + extra);
  const std::string law = "contact_law = \"linear\"";
  text.replace(text.find(law), law.size(), "contact_law = \"hertz_mindlin\"");
  const std::string mass = "damping_mass = \"effective\"";
  if (!keep_damping_mass) text.replace(text.find(mass), mass.size(), "");
  return text;
}
TEST_F(BadCase, HertzMindlinCaseIsValid) { EXPECT_EQ(check(hertz_case("poisson_ratio = 0.3")).code, 0); }
TEST_F(BadCase, LinearKeyGivenToHertzMindlin) {
  const Outcome o = check(hertz_case("", true));
  expect_located(o, "material.damping_mass");
  EXPECT_NE(o.err.find("\"linear\""), std::string::npos) << o.err;
}
TEST_F(BadCase, HertzMindlinKeyGivenToLinear) {
  expect_located(check(edited("stiffness = \"1000 N/m\"", "youngs_modulus = \"5 MPa\"")), "material.youngs_modulus");
  expect_located(check(edited("stiffness = \"1000 N/m\"", "wall_poisson_ratio = 0.3")), "material.wall_poisson_ratio");
}
TEST_F(BadCase, HertzMindlinWithoutYoungsModulus) {
  std::string text = hertz_case();
  text.replace(text.find("youngs_modulus = \"5 MPa\""), 24, "");
  expect_one_line_error(check(text), "needs youngs_modulus");
}
TEST_F(BadCase, PoissonRatioOutsideItsRange) {
  for (const char* nu : {"0.5", "-1", "0.7", "nan"})
    expect_located(check(hertz_case(std::string("poisson_ratio = ") + nu)), "material.poisson_ratio");
  expect_located(check(hertz_case("wall_poisson_ratio = 0.5")), "material.wall_poisson_ratio");
}
TEST_F(BadCase, YoungsModulusNotPositiveOrNotAPressure) {
  for (const char* e : {"\"0 MPa\"", "\"-5 MPa\"", "\"5 N/m\""}) {
    std::string text = hertz_case();
    text.replace(text.find("\"5 MPa\""), 7, e);
    expect_located(check(text), "material.youngs_modulus");
  }
  expect_located(check(hertz_case("wall_youngs_modulus = 0")), "material.wall_youngs_modulus");
}
TEST_F(BadCase, HertzMindlinTimeStepAboveTheRayleighCriterion) {
  std::string text = hertz_case();
  text.replace(text.find("\"5 MPa\""), 7, "\"5 GPa\"");
  const Outcome o = check(text);
  expect_located(o, "simulation.time_step");
  EXPECT_NE(o.err.find("Rayleigh"), std::string::npos) << o.err;
}
TEST_F(BadCase, HertzMindlinIsNotCoarseGrained) {
  std::string text = hertz_case();
  text.replace(text.find("coarse_grain = 1"), 16, "coarse_grain = 2");
  expect_located(check(text), "coarse_grain");
}
TEST_F(BadCase, RollingResistanceKeys) {
  const std::string none = "rolling_resistance = \"none\"";
  EXPECT_EQ(check(edited(none, "rolling_resistance = \"constant\"\nrolling_friction = 0.05")).code, 0);
  expect_one_line_error(check(edited(none, "rolling_resistance = \"constant\"")), "needs rolling_friction");
  expect_located(check(edited(none, "rolling_friction = 0.05")), "material.rolling_friction");
  expect_located(check(edited(none, "wall_rolling_friction = 0.05")), "material.wall_rolling_friction");
  expect_located(check(edited(none, "rolling_resistance = \"constant\"\nrolling_friction = -0.1")),
                 "material.rolling_friction");
  expect_located(check(edited(none, "rolling_resistance = \"type_b\"")), "material.rolling_resistance");
  // EPSD: its μ_r, and its dashpot η_r, a key of EPSD alone.
  EXPECT_EQ(check(edited(none, "rolling_resistance = \"epsd\"\nrolling_friction = 0.05\nrolling_damping = 0.2")).code,
            0);
  expect_one_line_error(check(edited(none, "rolling_resistance = \"epsd\"")), "needs rolling_friction");
  expect_located(check(edited(none, "rolling_resistance = \"epsd\"\nrolling_friction = 0.05\nrolling_damping = -1")),
                 "material.rolling_damping");
  expect_located(check(edited(none, "rolling_resistance = \"constant\"\nrolling_friction = 0.05\nrolling_damping = 0.2")),
                 "material.rolling_damping");
  expect_located(check(edited(none, "rolling_damping = 0.2")), "material.rolling_damping");
}
TEST_F(BadCase, TangentialFormulation) {
  const std::string lammps = "tangential = \"lammps\"";  // the reference case's default, written out
  EXPECT_EQ(check(edited(lammps, "tangential = \"liggghts\"")).code, 0);  // what check prints: mixture_run.py
  expect_located(check(edited(lammps, "tangential = \"hooke\"")), "material.tangential");
}
TEST_F(BadCase, CohesionKeys) {
  const std::string none = "cohesion = \"none\"";
  const auto with = [&](const std::string& lines) {
    std::string text = hertz_case();
    text.replace(text.find(none), none.size(), lines);
    return text;
  };
  EXPECT_EQ(check(with("cohesion = \"sjkr\"\ncohesion_energy_density = \"1e5 J/m3\"")).code, 0);
  expect_one_line_error(check(with("cohesion = \"sjkr\"")), "needs cohesion_energy_density");
  expect_located(check(with("cohesion_energy_density = 1e5")), "material.cohesion_energy_density");
  expect_located(check(with("cohesion = \"sjkr\"\ncohesion_energy_density = \"1e5 N/m\"")),
                 "material.cohesion_energy_density");
  expect_located(check(with("cohesion = \"sjkr\"\ncohesion_energy_density = -1")),
                 "material.cohesion_energy_density");
  expect_located(check(with("cohesion = \"jkr\"")), "material.cohesion");
  // On the linear spring: refused, with the reason.
  const Outcome o = check(edited(none, "cohesion = \"sjkr\"\ncohesion_energy_density = 1e5"));
  expect_located(o, "material.cohesion");
  EXPECT_NE(o.err.find("hertz_mindlin"), std::string::npos) << o.err;
}
// The reference case with [particles.size] holding `lines` (and no material.diameter).
std::string sized_case(const std::string& lines) {
  std::string text = edited("diameter = \"1.5 mm\"", "");
  const std::string spacing = "spacing = \"1.65 mm\"";
  text.replace(text.find(spacing), spacing.size(), "spacing = \"2.5 mm\"");
  text.replace(text.find("[fill]"), 6, "[particles.size]\n" + lines + "\n[fill]");
  return text;
}
TEST_F(BadCase, SizeDistributions) {
  EXPECT_EQ(check(sized_case("distribution = \"normal\"\nmean = \"1.5 mm\"\nstd = \"0.2 mm\"\nmin = \"1.1 mm\"\n"
                             "max = \"1.9 mm\"")).code, 0);
  EXPECT_EQ(check(sized_case("distribution = \"sieve\"\nedges = [\"1 mm\", \"1.2 mm\", \"2 mm\"]\n"
                             "mass_fractions = [0.5, 0.5]")).code, 0);
  // Fractions that do not sum to 1, one too few, edges that do not ascend.
  const std::string edges = "distribution = \"sieve\"\nedges = [\"1 mm\", \"1.2 mm\", \"2 mm\"]\n";
  expect_located(check(sized_case(edges + "mass_fractions = [0.5, 0.4]")), "particles.size.mass_fractions");
  expect_located(check(sized_case(edges + "mass_fractions = [1.0]")), "particles.size.mass_fractions");
  expect_located(check(sized_case("distribution = \"sieve\"\nedges = [\"1 mm\", \"1 mm\"]\nmass_fractions = [1]")),
                 "particles.size.edges");
  expect_located(check(sized_case("distribution = \"sieve\"\nedges = [\"1 N\", \"2 N\"]\nmass_fractions = [1]")),
                 "particles.size.edges");
  // Cut-offs that leave nothing, or nearly nothing, of the distribution.
  const std::string normal = "distribution = \"normal\"\nmean = \"1.5 mm\"\nstd = \"0.01 mm\"\n";
  expect_located(check(sized_case(normal + "min = \"1.8 mm\"\nmax = \"1.9 mm\"")), "particles.size.min");
  expect_located(check(sized_case(normal + "min = \"1.9 mm\"\nmax = \"1.8 mm\"")), "particles.size.max");
  // A key of another kind, a missing key, a σ_g of 1, an unknown kind.
  expect_located(check(sized_case("distribution = \"fixed\"\ndiameter = \"1.5 mm\"\nstd = \"0.1 mm\"")),
                 "particles.size.std");
  expect_one_line_error(check(sized_case("distribution = \"normal\"\nmean = \"1.5 mm\"")), "needs std");
  expect_located(check(sized_case("distribution = \"lognormal\"\nmedian = \"1.5 mm\"\ngeometric_std = 1\n"
                                  "min = \"1 mm\"\nmax = \"2 mm\"")),
                 "particles.size.geometric_std");
  expect_located(check(sized_case("distribution = \"bimodal\"")), "particles.size.distribution");
  // The material's diameter as well as the sizes; a lattice narrower than the largest bead.
  std::string both = sized_case("distribution = \"fixed\"\ndiameter = \"1.5 mm\"");
  both.replace(both.find("density ="), 9, "diameter = \"1 mm\"\ndensity =");
  expect_located(check(both), "material.diameter");
  std::string tight = sized_case("distribution = \"fixed\"\ndiameter = \"3 mm\"");
  expect_located(check(tight), "particles.spacing");
  std::string coarse = sized_case("distribution = \"fixed\"\ndiameter = \"1.5 mm\"");
  coarse.replace(coarse.find("coarse_grain = 1"), 16, "coarse_grain = 2");
  expect_located(check(coarse), "coarse_grain");
}
TEST_F(BadCase, ChoiceNotAllowed) { expect_located(check(edited("\"effective\"", "\"heavy\"")), "material.damping_mass"); }
TEST_F(BadCase, UnknownShapeType) { expect_located(check(edited("\"box_interior\"", "\"box_inside\"")), "body[0].shape[0].type"); }
TEST_F(BadCase, BoxMaxBelowMin) { expect_located(check(edited("max = [0.02, 0.04, 0.02]", "max = [0.02, -0.04, 0.02]")), "body[0].shape[0].max"); }
TEST_F(BadCase, ZeroAxis) { expect_located(check(edited("axis = [0, 0, 1]", "axis = [0, 0, 0]")), "body[1].rotation.axis"); }
TEST_F(BadCase, VectorWithTwoComponents) { expect_located(check(edited("gravity = [0, -9.81, 0]", "gravity = [0, -9.81]")), "simulation.gravity"); }
TEST_F(BadCase, UnknownKeyInRotation) { expect_located(check(edited("ramp =", "rampe =")), "body[1].rotation.rampe"); }
TEST_F(BadCase, JitterTooLarge) { expect_located(check(edited("jitter = \"0.05 mm\"", "jitter = \"0.5 mm\"")), "particles.jitter"); }
TEST_F(BadCase, BodyWithoutShapes) {
  std::string text = reference_text();
  text = text.substr(0, text.find("[[body]]")) + "[[body]]\nname = \"empty\"\n";
  expect_located(check(text), "body[0]");
}
TEST_F(BadCase, NoBodyAtAll) {
  std::string text = reference_text();
  text = text.substr(0, text.find("[[body]]"));
  expect_one_line_error(check(text), "no [[body]]");
}
TEST_F(BadCase, TomlSyntaxError) { expect_one_line_error(check(edited("count = 500", "count = = 500")), "case.toml:"); }
TEST_F(BadCase, EmptyFile) { expect_one_line_error(check(""), "case.toml"); }
TEST_F(BadCase, BinaryGarbage) {
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk.push_back(static_cast<char>((i * 7919) % 256));
  expect_one_line_error(check(junk), "case.toml");
}
TEST_F(BadCase, MissingFile) { expect_one_line_error(run("check " + (dir / "nothing.toml").string()), "no such case file"); }
TEST_F(BadCase, TooManyParticlesToFit) {
  const fs::path file = dir / "case.toml";
  std::ofstream(file) << edited("count = 500", "count = 90000");
  const Outcome o = run("run " + file.string() + " --out " + (dir / "out").string() + " -q");
  expect_one_line_error(o, "particles.count");
  EXPECT_FALSE(fs::exists(dir / "out")) << "a failed start must not create outputs";
}
TEST_F(BadCase, CoarseGrainBelowOne) { expect_located(check(edited("coarse_grain = 1", "coarse_grain = 0.5")), "coarse_grain"); }
TEST_F(BadCase, FillBedMissing) {
  std::ofstream(dir / "case.toml") << edited("# bed = \"settled.bin\"", "bed = \"nothing.bin\"");
  const Outcome o = run("run " + (dir / "case.toml").string() + " --out " + (dir / "out").string() + " -q");
  expect_one_line_error(o, "nothing.bin");
  EXPECT_FALSE(fs::exists(dir / "out")) << "a failed start must not create outputs";
}
TEST_F(BadCase, FillBedOfAnotherCount) {
  ASSERT_EQ(run("place " + kReference + " --snapshot " + (dir / "bed.bin").string()).code, 0);
  std::string text = edited("# bed = \"settled.bin\"", "bed = \"bed.bin\"");
  text.replace(text.find("count = 500"), 11, "count = 400");
  std::ofstream(dir / "case.toml") << text;
  const Outcome o = run("run " + (dir / "case.toml").string() + " --out " + (dir / "out").string() + " -q");
  expect_one_line_error(o, "holds 500 beads; the case has 400");
  EXPECT_FALSE(fs::exists(dir / "out"));
}
TEST_F(BadCase, UnknownCommandLineOption) { expect_one_line_error(run("run --frobnicate x.toml"), "frobnicate"); }
TEST_F(BadCase, BadThreadCount) { expect_one_line_error(run("run " + kReference + " --threads 0"), "threads"); }
TEST_F(BadCase, NoCommand) { expect_one_line_error(run(""), "subcommand"); }
TEST_F(BadCase, RunWithoutCase) { expect_one_line_error(run("run"), "case file"); }
TEST_F(BadCase, ResumeWithOut) {
  expect_one_line_error(run("run --resume " + dir.string() + " --out " + (dir / "x").string()), "--out");
}

TEST_F(BadCase, RuntimeGuardStopsWithADiagnosticAndExitCodeOne) {
  // Beads thrown at the floor far faster than the case allows.
  const fs::path out = dir / "guard";
  std::ofstream(dir / "case.toml") << edited("initial_velocity = [0, 0, 0]", "initial_velocity = [0, -40, 0]");
  const Outcome o = run("run " + (dir / "case.toml").string() + " -q --out " + out.string());
  EXPECT_EQ(o.code, 1);
  std::ifstream in(out / "summary.json");
  const std::string summary{std::istreambuf_iterator<char>(in), {}};
  EXPECT_NE(summary.find("runtime guard"), std::string::npos) << summary;
  EXPECT_NE(summary.find("particle id"), std::string::npos) << summary;
  EXPECT_NE(summary.find("in contact with wall 'box'"), std::string::npos) << summary;
}

TEST_F(BadCase, BenchOfAStateThatAGuardStopsEndsWithAnErrorNotACrash) {
  // A run folder stopped one step before its beads hit the floor too fast.
  const fs::path out = dir / "edge";
  std::ofstream(dir / "case.toml") << edited("initial_velocity = [0, 0, 0]", "initial_velocity = [0, -40, 0]");
  ASSERT_EQ(run("run " + (dir / "case.toml").string() + " -q --stop-at-step 1 --out " + out.string()).code, 3);
  const fs::path json = dir / "bench.json";
  const Outcome o = run("bench --from-run " + out.string() + " -s 20 -t 1 --json " + json.string());
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("blendem: error: bench stopped by a runtime guard: overlap of"), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("terminate"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(json)) << "no figures of a run that stopped";
}

TEST_F(BadCase, ExistingOutputIsNotOverwrittenWithoutForce) {
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "earlier results";
  const Outcome o = run("run " + kReference + " --out " + out.string() + " -q");
  expect_one_line_error(o, "--force");
  std::ifstream in(out / "summary.json");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "earlier results");
}

TEST_F(BadCase, UnwritableOutputFolder) {
  expect_one_line_error(run("run " + kReference + " --out /proc/blendem-cannot-be-here -q"), "output folder");
}

}  // namespace
