// Launched as several MPI ranks (mpirun -np N, srun with an MPI plugin), a
// blendem built without MPI refuses `run` and `bench` at once in one line
// (each copy would run the whole case into the same folder), writing
// nothing, and says how to build with MPI; `study` is refused by any build;
// as one rank each runs. (With MPI, `run` across ranks: tests/mpi/mpi_run.py, under a real mpirun.)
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
#ifndef BLENDEM_WITH_MPI
    const Outcome o = run("run " + file.string() + " --out " + out.string());
    expect_one_line_error(o, "launched as 2 MPI ranks (OMPI_COMM_WORLD_SIZE=2)");
    EXPECT_NE(o.err.find("built without MPI: install libopenmpi-dev"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(out));
#endif
    const Outcome study = run("study " + file.string());
    expect_one_line_error(study, "launched as 2 MPI ranks (OMPI_COMM_WORLD_SIZE=2)");
    // check reads and writes nothing: it is not refused.
    EXPECT_EQ(run("check " + file.string()).code, 0);
  }
  {
    const LauncherVariable ranks("PMI_SIZE", "3");
#ifndef BLENDEM_WITH_MPI
    expect_one_line_error(run("bench -n 1000 -s 1"), "launched as 3 MPI ranks (PMI_SIZE=3)");
#endif
    expect_one_line_error(run("study " + file.string()), "launched as 3 MPI ranks (PMI_SIZE=3)");
  }
  {  // One rank is a plain run.
    const LauncherVariable ranks("OMPI_COMM_WORLD_SIZE", "1");
    EXPECT_EQ(run("bench -n 1000 -s 1 --cache " + (dir / "cache").string()).code, 0);
  }
}

}  // namespace
}  // namespace bad_input
