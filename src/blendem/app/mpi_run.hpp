#pragma once
// `blendem run` launched as several MPI ranks (mpirun -np N, srun): built
// with MPI only (BLENDEM_WITH_MPI). Rank 0 is the run as in one process: it
// reads the case, fills or resumes, writes every output and the checkpoints,
// and steps through a RunStepper that hands the steps to every rank
// (parallel/mpi_ranks.hpp) and gathers the whole state back for the outputs.
// The other ranks serve rank 0 until it says the run is over, reading the
// case's model once rank 0 has (its walls' grids then come from the cache). A checkpoint is the whole state, so any rank count resumes it.
#include "blendem/app/commands.hpp"

namespace blendem {

// MPI_Init, the run on every rank, MPI_Finalize; the exit code of the run
// (rank 0's; the other ranks 0).
int run_across_ranks(const RunOptions& options);

// `mpirun -np N blendem bench` (app/mpi_bench.cpp): the built-in bed or mixer
// across the ranks, with each rank's beads, ghosts, bytes sent and time in MPI.
int bench_across_ranks(const BenchOptions& options);

}  // namespace blendem
