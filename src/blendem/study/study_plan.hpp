#pragma once
// A study file (STUDY.toml) turned into the list of cases to run: explicit case
// files, and/or a matrix of values for any case keys over a base case (every
// combination). Each matrix case is written out as a case file of its own.
#include <cstddef>
#include <string>
#include <vector>

namespace blendem {

struct StudyCase {
  std::string name;  // the run folder's name, unique in the study
  std::string file;  // the case file to run (absolute); empty for a matrix case until it is written
  std::string text;  // its TOML text (a matrix case; empty for an explicit one)
};

// What each case's job asks of a Slurm cluster (`[slurm]`; `blendem study
// --scheduler slurm`): `ranks` processes per case (mpirun), `threads` cores each.
struct SlurmSettings {
  int ranks = 1;          // MPI ranks of each case's job (more than 1: a build with MPI)
  double time_limit = 0;  // s, each job's; 0: the partition's default
  std::string partition;  // empty: the cluster's default
  std::vector<std::string> sbatch_options;  // passed to sbatch as they are (e.g. "--account=proj")
};

struct StudyPlan {
  std::string name, file;
  int parallel = 1;   // cases at a time
  int threads = 1;    // OpenMP threads of each case
  SlurmSettings slurm;
  std::vector<StudyCase> cases;
};

// A study expands to at most this many cases; more is refused before any
// file is written (split it into several studies).
inline constexpr std::size_t kMaxStudyCases = 1000;

// Reads and checks the study file. Throws InputError naming the file, line and key.
StudyPlan read_study(const std::string& file);

}  // namespace blendem
