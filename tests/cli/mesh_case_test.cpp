// Meshes in case files through the real command line: the generated mixer as
// two mesh bodies, its placement report, a run that stops and resumes on the
// run folder's own copy of the meshes, and the errors of bad meshes (one
// line, exit code 2).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kExe = BLENDEM_EXE;

struct Outcome {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class MeshCase : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("blendem_mesh_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  Outcome run(const std::string& args) {
    const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
    const std::string cmd = "BLENDEM_CACHE=" + (dir / "cache").string() + " " + kExe + " " + args + " >" +
                            out.string() + " 2>" + err.string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return dir / name;
  }
  void expect_one_line_error(const Outcome& o, const std::string& needle) {
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << o.err;
    ASSERT_FALSE(o.err.empty());
    EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << "not one line: " << o.err;
  }
  // A case of 4 mm beads in a mixer given as mesh files.
  std::string mixer_case(const std::string& casing, const std::string& blade, const std::string& extra = "") {
    return "[material]\ndiameter = \"4 mm\"\n[simulation]\ntime_step = \"5e-5 s\"\nduration = \"0.01 s\"\n"
           "[[body]]\nname = \"casing\"\nmesh = \"" + casing + "\"\nunit = \"mm\"\n" + extra +
           "[[body]]\nname = \"blade\"\nmesh = \"" + blade + "\"\nunit = \"mm\"\n"
           "[body.rotation]\naxis_point = [\"0 mm\", \"65 mm\", \"0 mm\"]\naxis = [0, 0, 1]\nspeed = \"60 rpm\"\n"
           "[particles]\ncount = 2000\nlattice = \"fcc\"\nspacing = \"4.4 mm\"\njitter = \"0.1 mm\"\n"
           "[output]\nseries_interval = \"0.001 s\"\n";
  }
  void make_mixer() {
    const Outcome g = run("geometry ribbon-mixer --set pitch=\"100 mm\" --out " + (dir / "mixer").string());
    ASSERT_EQ(g.code, 0) << g.err;
  }
};

TEST_F(MeshCase, GeneratedMixerWritesClosedMeshesAndADrawing) {
  make_mixer();
  for (const char* f : {"casing.stl", "blade.stl", "mixer.png", "mixer.json"}) EXPECT_TRUE(fs::exists(dir / "mixer" / f)) << f;
  EXPECT_EQ(slurp(dir / "mixer" / "mixer.png").substr(1, 3), "PNG");
  // Not over an earlier result without --force.
  expect_one_line_error(run("geometry ribbon-mixer --out " + (dir / "mixer").string()), "--force");
  expect_one_line_error(run("geometry ribbon-mixer --set pitch=\"3 kg\" --out " + (dir / "m2").string()), "pitch");
  expect_one_line_error(run("geometry ribbon-mixer --set pich=1 --out " + (dir / "m2").string()), "pich");
}

TEST_F(MeshCase, MeshBodiesPlaceAndDetectTheContainer) {
  make_mixer();
  const fs::path c = write("mixer.toml", mixer_case("mixer/casing.stl", "mixer/blade.stl"));
  const Outcome o = run("place " + c.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("placed 2000 beads"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("fill fraction"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("0 leaks"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("taken as a container"), std::string::npos) << o.out;  // side = "auto" found the casing
}

TEST_F(MeshCase, RunStopsAndResumesOnItsOwnCopyOfTheMeshes) {
  make_mixer();
  const fs::path c = write("mixer.toml", mixer_case("mixer/casing.stl", "mixer/blade.stl"));
  const std::string straight = (dir / "straight").string(), split = (dir / "split").string();
  ASSERT_EQ(run("run " + c.string() + " --quiet --out " + straight).code, 0);
  ASSERT_EQ(run("run " + c.string() + " --quiet --stop-at-step 100 --out " + split).code, 3);
  fs::rename(dir / "mixer", dir / "moved");  // the run must not need the originals any more
  const Outcome r = run("run --quiet --resume " + split);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(split) / "meshes" / "blade.stl"));
  EXPECT_EQ(slurp(fs::path(straight) / "checkpoint.bin"), slurp(fs::path(split) / "checkpoint.bin"));
  EXPECT_EQ(slurp(fs::path(straight) / "labels.bin"), slurp(fs::path(split) / "labels.bin"));
}

TEST_F(MeshCase, MissingMeshFile) {
  expect_one_line_error(run("check " + write("c.toml", mixer_case("nothing.stl", "none.stl")).string()), "nothing.stl");
}

TEST_F(MeshCase, OpenMeshInACase) {
  write("open.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 10 0 0\nvertex 0 10 0\nendloop\n"
                    "endfacet\nendsolid t\n");
  make_mixer();
  expect_one_line_error(run("check " + write("c.toml", mixer_case("open.stl", "mixer/blade.stl")).string()),
                        "not closed");
}

TEST_F(MeshCase, ImplausibleUnit) {
  make_mixer();
  std::string text = mixer_case("mixer/casing.stl", "mixer/blade.stl");
  text.replace(text.find("unit = \"mm\""), 11, "unit = \"km\"");
  expect_one_line_error(run("check " + write("c.toml", text).string()), "is the unit right");
}

TEST_F(MeshCase, MixerParameterErrorsNameTheKey) {
  const std::string base = "[material]\ndiameter = \"4 mm\"\n[simulation]\ntime_step = \"5e-5 s\"\n[particles]\n"
                           "count = 10\n[mixer]\ntype = \"ribbon_mixer\"\nsdf_spacing = \"2 mm\"\n";
  expect_one_line_error(run("check " + write("a.toml", base + "pitchh = \"100 mm\"\n").string()), "mixer.pitchh");
  expect_one_line_error(run("check " + write("b.toml", base + "outer_ribbon_diameter = \"140 mm\"\n").string()),
                        "mixer.outer_ribbon_diameter");
  std::string paddle = base;
  paddle.replace(paddle.find("\"ribbon_mixer\""), 14, "\"paddle\"");
  expect_one_line_error(run("check " + write("c.toml", paddle).string()), "mixer.type");
}

TEST_F(MeshCase, SdfCommandBakesAndExportsVdb) {
  make_mixer();
  const Outcome o = run("sdf " + (dir / "mixer" / "casing.stl").string() + " --side inside --radius \"2 mm\" --out " +
                        (dir / "casing.sdf").string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_GT(fs::file_size(dir / "casing.sdf"), 1000u);
  EXPECT_EQ(run("sdf " + (dir / "mixer" / "blade.stl").string() + " --radius \"2 mm\" --out " +
                (dir / "blade.vdb").string()).code, 0);
  EXPECT_GT(fs::file_size(dir / "blade.vdb"), 1000u);
  expect_one_line_error(run("sdf " + (dir / "mixer" / "blade.stl").string() + " --side above --out x.sdf"), "--side");
}

// An ASCII STL of a cube of side `a` at `x0` along x (both in the file's unit).
std::string ascii_cube(double a, double x0) {
  const double v[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::string s = "solid cube\n";
  for (const auto& t : f) {
    s += "facet normal 0 0 0\nouter loop\n";
    for (int k : t)
      s += "vertex " + std::to_string(x0 + a * v[k][0]) + " " + std::to_string(a * v[k][1]) + " " +
           std::to_string(a * v[k][2]) + "\n";
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid cube\n";
}

TEST_F(MeshCase, AMeshFarOutsideEveryContainerIsWarnedOfByName) {
  make_mixer();
  write("far.stl", ascii_cube(10, 5000));  // 10 mm, 5 m away along x
  const std::string extra_body = "[[body]]\nname = \"stray\"\nmesh = \"far.stl\"\nunit = \"mm\"\n";
  const fs::path c = write("far.toml", mixer_case("mixer/casing.stl", "mixer/blade.stl") + extra_body);
  const Outcome o = run("check " + c.string());
  EXPECT_EQ(o.code, 0) << o.err;
  const std::string all = o.out + o.err;
  EXPECT_NE(all.find("far.stl (body 'stray') lies 4."), std::string::npos) << all;
  // The casing's box does not hold it, so there is no container (auto side) either.
  EXPECT_NE(all.find("m away from every other body"), std::string::npos) << all;
  EXPECT_NE(all.find("no casing is taken as the container"), std::string::npos) << all;
  // A container given as such: measured from it.
  const fs::path given = write("given.toml", mixer_case("mixer/casing.stl", "mixer/blade.stl", "container = true\n") +
                                               extra_body);
  const Outcome g = run("check " + given.string());
  EXPECT_NE((g.out + g.err).find("m outside every container"), std::string::npos) << g.out + g.err;
  // Beside the casing, no word of it.
  write("near.stl", ascii_cube(10, 0));
  const std::string near_body = "[[body]]\nname = \"inside\"\nmesh = \"near.stl\"\nunit = \"mm\"\n";
  const Outcome n = run("check " + write("near.toml", mixer_case("mixer/casing.stl", "mixer/blade.stl") + near_body).string());
  EXPECT_EQ((n.out + n.err).find(" lies "), std::string::npos) << n.out + n.err;
}

TEST_F(MeshCase, AClosedMeshOfNoVolumeIsRefused) {
  make_mixer();
  write("sheet.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 10 0 0\nvertex 0 10 0\n"
                     "endloop\nendfacet\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 10 0\n"
                     "vertex 10 0 0\nendloop\nendfacet\nendsolid s\n");
  const std::string body = "[[body]]\nname = \"flat\"\nmesh = \"sheet.stl\"\nunit = \"mm\"\n";
  const fs::path c = write("flat.toml", mixer_case("mixer/casing.stl", "mixer/blade.stl") + body);
  expect_one_line_error(run("check " + c.string()), "sheet.stl: the mesh encloses no volume");
}

}  // namespace
