// Launched as several MPI ranks (mpirun -np N, srun with an MPI plugin), this
// one-process blendem refuses at once in one line (each copy would run the
// whole case into the same folder), writing nothing; as one rank it runs.
#include <cstdlib>

#include "bad_case_fixture.hpp"

namespace bad_input {
namespace {

// Sets a launcher's variable for the children of this test, and clears it after.
struct LauncherVariable {
  const char* name;
  LauncherVariable(const char* n, const char* value) : name(n) { ::setenv(name, value, 1); }
  ~LauncherVariable() { ::unsetenv(name); }
};

TEST_F(BadCase, SeveralMpiRanksAreRefusedBeforeAnythingIsWritten) {
  const fs::path file = dir / "case.toml", out = dir / "out";
  std::ofstream(file, std::ios::binary) << reference_text();
  {
    const LauncherVariable ranks("OMPI_COMM_WORLD_SIZE", "2");
    const Outcome o = run("run " + file.string() + " --out " + out.string());
    expect_one_line_error(o, "launched as 2 MPI ranks (OMPI_COMM_WORLD_SIZE=2)");
    EXPECT_NE(o.err.find("run it without mpirun"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(out));
    // check reads and writes nothing: it is not refused.
    EXPECT_EQ(run("check " + file.string()).code, 0);
  }
  {
    const LauncherVariable ranks("PMI_SIZE", "3");
    expect_one_line_error(run("bench -n 1000 -s 1"), "launched as 3 MPI ranks (PMI_SIZE=3)");
  }
  {  // One rank is a plain run.
    const LauncherVariable ranks("OMPI_COMM_WORLD_SIZE", "1");
    EXPECT_EQ(run("bench -n 1000 -s 1 --cache " + (dir / "cache").string()).code, 0);
  }
}

}  // namespace
}  // namespace bad_input
