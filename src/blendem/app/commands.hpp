#pragma once
// The `blendem` subcommands; each returns the process exit code.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace blendem {

// Exit codes, documented in `blendem --help`.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;    // a run stopped by a guard or an I/O failure
inline constexpr int kExitBadInput = 2;   // a bad case file, argument or input file
inline constexpr int kExitInterrupted = 3;  // stopped by a signal (or --stop-at-step) after a checkpoint

struct RunOptions {
  std::string case_file, out_dir, resume_dir;
  int threads = 0;
  bool force = false, quiet = false;
  int ranks = 1;  // MPI ranks the run is launched as (app/mpi_run.cpp sets it)
  std::uint64_t stop_at_step = 0;  // 0: run to the end
};
struct RunStepper;
// `stepper`: how the run steps when not in this process alone (app/mpi_run.hpp); null: here.
int run_command(const RunOptions& options, RunStepper* stepper = nullptr);

int check_command(const std::string& case_file);

struct BenchOptions {
  std::string bench_case = "bed";  // "bed" (issue 6's settled box) or "mixer" (the reference ribbon mixer)
  std::size_t particles = 0;       // 0: 100 000 for the bed, 400 000 for the mixer
  int steps = 200;
  int threads = 0;
  std::string json_file, cache_dir;
  std::string from_run;  // benchmark the state of this run folder's checkpoint instead
  // The contact law of the bed or mixer: "linear" (Table 1), "hertz_mindlin"
  // "hertz_mindlin+rolling" (the constant torque) or "hertz_mindlin+epsd"
  // (E = 5 MPa, ν = 0.3, μ_r = 0.1: the same beads).
  std::string law = "linear";
  bool bidisperse = false;  // the bed of 1.5 and 3 mm beads (equal volumes, 8:1 by count)
};
int bench_command(const BenchOptions& options);

struct RibbonMixerOptions {
  std::vector<std::string> settings;  // key=value
  std::string out_dir;
  bool force = false;
};
int ribbon_mixer_command(const RibbonMixerOptions& options);

struct ReportOptions {
  std::string run_dir, html_file;
  int pictures = 6;
  std::vector<double> picture_times;  // s
};
int report_command(const ReportOptions& options);

struct StudyOptions {
  std::string study_file, out_dir;
  int parallel = 0, threads = 0;  // 0: the study file's
  bool dry_run = false;
  std::string scheduler = "local";  // "local": child processes here; "slurm": one batch job a case
  bool status = false;  // print each case's state, run nothing
  bool report = false;  // build the reports of the finished cases, run nothing
};
int study_command(const StudyOptions& options);

struct SdfOptions {
  std::string mesh_file, out_file, unit = "mm", side = "outside", radius = "0.75 mm", spacing, band;
  bool force = false;
};
int sdf_command(const SdfOptions& options);

struct PlaceOptions {
  std::string case_file, snapshot_file;
};
int place_command(const PlaceOptions& options);

// More threads than this per core only wait on one another (100 steps a
// minute at --threads 4096 on 2 cores): refused, exit 2.
inline constexpr int kMaxThreadsPerCore = 4;
// Throws InputError when `threads` exceeds kMaxThreadsPerCore per usable core;
// `what` names where the count came from ("--threads 64").
void check_thread_count(int threads, const std::string& what);
// Applies --threads (0: OMP_NUM_THREADS or all cores); returns the count used
// and warns on stderr when it exceeds usable_cores(). Throws InputError (the
// check above) before it changes anything.
int apply_thread_count(int threads);
// The cores this process may run on (its affinity).
int usable_cores();

// The warning for a share of the cores below kSharedCoresBelow (core/core_share.hpp), one line.
std::string shared_cores_warning(double share, int threads);
// The same for a run that was paused (looks_paused), not sharing its cores.
std::string paused_warning(double share, int threads);

}  // namespace blendem
