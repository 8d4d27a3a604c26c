// The blendem command line: parses arguments and hands over to a command.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "blendem/app/commands.hpp"
#ifdef BLENDEM_WITH_MPI
#include "blendem/app/mpi_run.hpp"
#endif
#include "blendem/core/version.hpp"
#include "blendem/geometry/ribbon_mixer.hpp"
#include "blendem/core/input_error.hpp"

namespace {

// The ranks this process was launched as one of (mpirun -np N, or srun with
// an MPI plugin), from the launchers' own variables; 1 when none is set.
int launched_ranks(std::string& variable) {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* value = std::getenv(name)) {
      variable = std::string(name) + "=" + value;
      return std::atoi(value);
    }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace blendem;
  CLI::App app{
      "blendem — DEM simulation of powder mixing with walls of any shape (signed distance functions).\n"
      "Exit codes: 0 success, 1 a run stopped by a runtime guard or an I/O failure, 2 bad input,\n"
      "3 interrupted by SIGINT/SIGTERM after writing a checkpoint (continue with `blendem run --resume DIR`).\n"
      "Start with:  blendem check cases/default.toml   then   blendem run cases/default.toml --out out/",
      "blendem"};
#ifdef BLENDEM_WITH_MPI
  app.set_version_flag("--version", std::string("blendem ") + kVersion + " (with MPI: mpirun -np N blendem run)");
#else
  app.set_version_flag("--version", std::string("blendem ") + kVersion + " (without MPI)");
#endif
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run",
      "Run a case file: place the particles, integrate for simulation.duration, and write into the output folder\n"
      "run.log, summary.json, series.csv (time, kinetic energy, largest overlap, contacts, each body's torque,\n"
      "power and force), snapshots/ (binary, see docs/FORMATS.md) and checkpoint.bin (every\n"
      "output.checkpoint_interval of wall-clock time, at the end, and on SIGINT/SIGTERM). An existing non-empty\n"
      "output folder is never overwritten without --force, and a folder that another run is writing is refused\n"
      "(it holds DIR/.lock). `--resume DIR` continues a run from its last checkpoint, bitwise as if it had not\n"
      "stopped (with the same thread count or not: results do not depend on it), once the folder is shown to hold\n"
      "what the checkpoint's run had written. The default folder is out/NAME, NAME the case's name: 1 to 100\n"
      "characters of A-Z a-z 0-9 . _ - +.\n"
      "Across MPI ranks (a build with MPI, see --version): `mpirun -np N blendem run CASE --threads T` writes the\n"
      "same files; a checkpoint resumes at any rank count (docs/SCALING.md for the split of a node).");
  run_cmd->add_option("case", run.case_file, "case file (TOML); every key is listed in cases/reference.toml");
  run_cmd->add_option("--resume", run.resume_dir, "continue the run in this output folder from its checkpoint");
  run_cmd->add_option("--stop-at-step", run.stop_at_step,
                      "write a checkpoint and stop (exit code 3) when this step is reached; for restart tests");
  run_cmd->add_option("--out,-o", run.out_dir, "output folder (default: out/<case name>)");
  run_cmd->add_option("--threads,-t", run.threads,
                      "OpenMP threads (default: OMP_NUM_THREADS or all cores; more than 4 a core are refused)")
      ->check(CLI::Range(1, 4096));
  run_cmd->add_flag("--force", run.force,
                    "write into an existing output folder, replacing its files (an earlier run's snapshots, VTK, "
                    "checkpoint and summary are removed first)");
  run_cmd->add_flag("--quiet,-q", run.quiet, "no progress output (the log file is still written)");

  std::string check_file;
  CLI::App* check_cmd = app.add_subcommand(
      "check",
      "Validate a case file without running it and print the derived quantities: particle mass, damping η of\n"
      "each kind of contact, the critical time step of Eq. 15, contact duration, and the overlap expected under\n"
      "the bed's own weight.");
  check_cmd->add_option("case", check_file, "case file (TOML)")->required();

  BenchOptions bench;
  CLI::App* bench_cmd = app.add_subcommand(
      "bench",
      "Benchmark the step on the reference bed: Table 1 beads on a 1.65 mm lattice filling a square box to\n"
      "82.5 mm, settled under gravity (settled once and cached), or in the reference mixer (--case mixer).\n"
      "Prints particle-steps/s, ns per particle-step, the share of their cores the threads got (well below 1:\n"
      "other processes ran on them, and the figures are not the machine's; it warns), bytes and contacts per\n"
      "particle, the time of each phase of the step, and of one analysis (mixing indices and surface field)\n"
      "and one VTK snapshot of the beads. Under `mpirun -np N` (a build with MPI): the bed or mixer across the\n"
      "ranks, with each rank's beads, ghosts, pairs, bytes sent a step, time in MPI and phases.");
  bench_cmd->add_option("--case", bench.bench_case,
                        "bed: the settled box of issue 6 (default); mixer: the reference ribbon mixer (SPEC §4,\n"
                        "SDF walls) filled with Table 1 beads and settled once (cached), the blade at 60 rpm")
      ->check(CLI::IsMember({"bed", "mixer"}));
  bench_cmd->add_option("--particles,-n", bench.particles, "number of beads (default 100000 for the bed, 400000 for the mixer)")
      ->check(CLI::Range(static_cast<std::size_t>(100), static_cast<std::size_t>(20'000'000)));
  bench_cmd->add_option("--steps,-s", bench.steps, "time steps to time (default 200)")->check(CLI::Range(1, 10'000'000));
  bench_cmd->add_option("--threads,-t", bench.threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::Range(1, 4096));
  bench_cmd->add_option("--json", bench.json_file, "also write the figures to this JSON file");
  bench_cmd->add_option("--from-run", bench.from_run,
                        "benchmark the state of a run folder's checkpoint (its case, walls and motion) instead: e.g.\n"
                        "the paper's mixer after `blendem run cases/paper/case_1-3.toml` stopped early; nothing is written");
  bench_cmd->add_option("--law", bench.law,
                        "the contact law: linear (Table 1, default), hertz_mindlin, hertz_mindlin+rolling or\n"
                        "hertz_mindlin+epsd (E = 5 MPa, ν = 0.3, unclamped; with the constant rolling torque or the\n"
                        "EPSD rolling spring–dashpot, μ_r = 0.1, η_r = 0.3), on the same settled beds")
      ->check(CLI::IsMember({"linear", "hertz_mindlin", "hertz_mindlin+rolling", "hertz_mindlin+epsd"}));
  bench_cmd->add_flag("--bidisperse", bench.bidisperse,
                      "the bed of Table 1 beads and beads of twice their diameter (equal volumes: eight small to one\n"
                      "large), mixed at random, settled once (cached)");
  bench_cmd->add_option("--cache", bench.cache_dir,
                        "folder for the settled beds (default: $BLENDEM_CACHE or ~/.cache/blendem)");

  CLI::App* geometry_cmd = app.add_subcommand("geometry", "Generate wall geometry.");
  geometry_cmd->require_subcommand(1);
  RibbonMixerOptions mixer;
  std::string mixer_keys;
  const RibbonMixerSpec defaults;
  for (const MixerParameter& p : ribbon_mixer_parameters()) {
    const double v = defaults.*p.value;
    char text[48];
    if (p.dimension == dim::length) std::snprintf(text, sizeof text, "\"%g mm\"", v * 1e3);
    else if (p.dimension == dim::angle) std::snprintf(text, sizeof text, "\"%g deg\"", v * 180 / 3.14159265358979);
    else std::snprintf(text, sizeof text, "%g", v);
    mixer_keys += std::string("\n  ") + p.key + " = " + text + ": " + p.help;
  }
  CLI::App* mixer_cmd = geometry_cmd->add_subcommand(
      "ribbon-mixer",
      "Write the reference ribbon mixer (SPEC §4) into --out: casing.stl and blade.stl (closed meshes, outward\n"
      "normals, in mm), mixer.json (the parameters, in SI) and mixer.png (front and top views).\n"
      "Parameters (--set key=value, a unit in the value, e.g. --set pitch=\"100 mm\"), with their defaults:\n  casing = trough: or box" +
          mixer_keys);
  mixer_cmd->add_option("--set", mixer.settings, "key=value; may be repeated");
  mixer_cmd->add_option("--out,-o", mixer.out_dir, "output folder")->required();
  mixer_cmd->add_flag("--force", mixer.force, "replace existing files");

  PlaceOptions place;
  CLI::App* place_cmd = app.add_subcommand(
      "place",
      "Place a case's particles without running it (no settling) and print the bed: its height, the fill\n"
      "fraction of the container's free volume, the solids fraction, the largest overlap and the leaks.");
  place_cmd->add_option("case", place.case_file, "case file (TOML)")->required();
  place_cmd->add_option("--snapshot", place.snapshot_file, "also write the placed bed as a snapshot (.bin)");

  SdfOptions sdf;
  CLI::App* sdf_cmd = app.add_subcommand(
      "sdf",
      "Bake a closed STL mesh into a signed distance grid by hand (a case bakes its meshes itself and caches\n"
      "them). --out FILE.sdf writes blendem's grid (docs/FORMATS.md); FILE.vdb writes an OpenVDB level set to\n"
      "look at (OpenVDB's sign: negative inside the mesh).");
  sdf_cmd->add_option("mesh", sdf.mesh_file, "STL file, ASCII or binary")->required();
  sdf_cmd->add_option("--out,-o", sdf.out_file, "output .sdf or .vdb file")->required();
  sdf_cmd->add_option("--unit", sdf.unit, "length unit of the mesh coordinates (default mm)");
  sdf_cmd->add_option("--side", sdf.side, "where the particles are: outside (a blade; default) or inside (a casing)");
  sdf_cmd->add_option("--radius", sdf.radius, "bead radius the defaults follow (default \"0.75 mm\")");
  sdf_cmd->add_option("--spacing", sdf.spacing, "grid spacing (default: radius/2)");
  sdf_cmd->add_option("--band", sdf.band, "how far into free space φ is exact (default: radius + 2 spacings)");
  sdf_cmd->add_flag("--force", sdf.force, "replace an existing output file");

  ReportOptions report;
  CLI::App* report_cmd = app.add_subcommand(
      "report",
      "Write the report of a run folder: DIR/report.html, one self-contained page (every figure embedded; it\n"
      "opens offline) with the case, the filled bed, the mixing indices against time and rotations per axis,\n"
      "the surface velocity field and profiles, torque and power, mixing-state pictures and the performance;\n"
      "and DIR/report/ with every figure as PNG and SVG, its data and its gnuplot script. Needs gnuplot.");
  report_cmd->add_option("dir", report.run_dir, "run folder (the --out of blendem run)")->required();
  report_cmd->add_option("--html", report.html_file, "write the page here instead of DIR/report.html");
  report_cmd->add_option("--pictures", report.pictures, "mixing-state pictures, spread over the snapshots (default 6)")
      ->check(CLI::Range(0, 1000));
  report_cmd
      ->add_option("--picture-times", report.picture_times,
                   "draw the snapshots nearest these times (s), e.g. --picture-times 0,5,10,20 as the paper's Figs 5-7")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);

  StudyOptions study;
  CLI::App* study_cmd = app.add_subcommand(
      "study",
      "Run a study: a list of case files and/or a matrix of values for any case keys over a base case\n"
      "(every combination), `parallel` cases at a time with `threads` threads each. Each case runs in\n"
      "OUT/<case name>/ (its log in OUT/logs/); a finished case is skipped and a stopped one resumed, so the\n"
      "same command continues a study. At the end: each case's report, and OUT/report.html and\n"
      "OUT/summary.csv across the cases. The keys of a study file are in cases/quick/study.toml.\n"
      "With --scheduler slurm each case to run is submitted as a Slurm batch job instead (its resources from\n"
      "the study's [slurm] table and `threads`), and one more job builds the reports after them; a job that\n"
      "reaches its time limit checkpoints, and the same command again resumes it. --status shows each case.");
  study_cmd->add_option("study", study.study_file, "study file (TOML)")->required();
  study_cmd->add_option("--out,-o", study.out_dir, "study folder (default: out/<study name>)");
  study_cmd->add_option("--parallel,-j", study.parallel, "cases at a time (default: the study's `parallel`)")
      ->check(CLI::Range(1, 256));
  study_cmd->add_option("--threads,-t", study.threads, "threads per case (default: the study's `threads`)")
      ->check(CLI::Range(1, 4096));
  study_cmd->add_flag("--dry-run", study.dry_run, "list the cases and what would be done, run nothing");
  study_cmd->add_option("--scheduler", study.scheduler, "local (child processes here; default) or slurm (sbatch)")
      ->check(CLI::IsMember({"local", "slurm"}));
  study_cmd->add_flag("--status", study.status,
                      "show each case's state (finished, stopped with a checkpoint, queued or running), run nothing");
  study_cmd->add_flag("--report", study.report, "build the reports of the finished cases, run nothing");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other input error.
    std::fprintf(stderr, "blendem: error: %s (see blendem --help)\n", e.what());
    return kExitBadInput;
  }
  // Launched as several ranks: `run` runs its case across them where this
  // build has MPI; otherwise, and for every other command, each copy would do
  // the whole work into the same files. Refused before anything is written.
  std::string variable;
  if (const int ranks = launched_ranks(variable); (*run_cmd || *bench_cmd || *study_cmd) && ranks > 1) {
#ifdef BLENDEM_WITH_MPI
    if (*run_cmd || *bench_cmd) {
      try {
        return *run_cmd ? run_across_ranks(run) : bench_across_ranks(bench);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "blendem: error: %s\n", e.what());
        return kExitFailure;
      }
    }
    std::fprintf(stderr,
                 "blendem: error: launched as %d MPI ranks (%s): `blendem study` runs as one process (its cases "
                 "run across ranks with `mpirun -np N blendem run`); run it without mpirun\n",
                 ranks, variable.c_str());
#else
    std::fprintf(stderr,
                 "blendem: error: launched as %d MPI ranks (%s), but this blendem was built without MPI: install "
                 "libopenmpi-dev and build again (make, or cmake -DBLENDEM_MPI=ON), or run it without mpirun, its "
                 "threads on the cores (--threads)\n",
                 ranks, variable.c_str());
#endif
    return kExitBadInput;
  }
  // The commands report their own failures; this is the last resort, so that
  // nothing they missed ends in std::terminate and a core dump.
  try {
    if (*run_cmd) return run_command(run);
    if (*check_cmd) return check_command(check_file);
    if (*bench_cmd) return bench_command(bench);
    if (*mixer_cmd) return ribbon_mixer_command(mixer);
    if (*sdf_cmd) return sdf_command(sdf);
    if (*place_cmd) return place_command(place);
    if (*report_cmd) return report_command(report);
    if (*study_cmd) return study_command(study);
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitFailure;
  }
  return kExitBadInput;
}
