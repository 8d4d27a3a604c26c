// `blendem run`: set-up of a new or resumed run; the loop is in run_loop.cpp.
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "blendem/app/commands.hpp"
#include "blendem/app/folder_lock.hpp"
#include "blendem/app/memory_estimate.hpp"
#include "blendem/app/run_loop.hpp"
#include "blendem/fill/coarsen.hpp"
#include "blendem/fill/placement.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/io/checkpoint.hpp"
#include "blendem/io/labels_file.hpp"
#include "blendem/io/snapshot.hpp"
#include "blendem/particles/spawn.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

// What --force removes of an earlier run's outputs before the new run writes
// its own: the files the new run may not write again (snapshots and VTK at
// other steps, a checkpoint, a summary), which would otherwise pass for its own.
void remove_earlier_outputs(const fs::path& dir) {
  std::error_code ec;
  for (const char* file : {"checkpoint.bin", "summary.json", "series.pvd"}) fs::remove(dir / file, ec);
  std::vector<fs::path> earlier;
  for (const char* sub : {"snapshots", "vtk"})
    for (const fs::directory_entry& e : fs::directory_iterator(dir / sub, ec)) {
      const std::string name = e.path().filename().string(), ext = e.path().extension().string();
      if ((name.rfind("snapshot_", 0) == 0 && ext == ".bin") || ext == ".vtp") earlier.push_back(e.path());
    }
  for (const fs::path& p : earlier) fs::remove(p, ec);
}

// Makes the output folder and locks it; refuses a non-empty one unless
// forced, and one that another run holds even then.
void prepare_output(const std::string& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError(dir + ": the output path exists and is not a folder");
    lock_folder_if_locked(dir);
    bool empty = true;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
      if (e.path().filename() != kLockFileName) empty = false;
    if (!empty && !force)
      throw InputError(dir + ": output folder exists and is not empty; pass --force to replace its files" +
                       (fs::exists(fs::path(dir) / "checkpoint.bin") ? ", or --resume to continue its run" : ""));
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder: " + ec.message());
  lock_folder(dir);
  if (force) remove_earlier_outputs(dir);
  const std::string probe = (fs::path(dir) / ".write-test").string();
  {
    std::ofstream test(probe);
    if (!test) throw InputError(dir + ": the output folder is not writable");
  }
  fs::remove(probe, ec);
  fs::create_directories(fs::path(dir) / "snapshots", ec);
}

// The smallest and largest diameter of type k's beads in the case.
std::pair<double, double> size_range(const Case& c, std::size_t k) {
  if (!c.particles.groups.empty()) {
    const ParticleGroup& g = c.particles.groups[k];
    const double d = c.model.materials.materials[k].diameter;
    return {g.smallest(d), g.largest(d)};
  }
  if (c.sized) return {c.size.smallest(), c.size.largest()};
  return {c.original_material.diameter, c.original_material.diameter};
}

// The beads of fill.bed, a settled bed of the case's original beads: as they
// are at l = 1, else the coarse bed built in the space they took. A bed of
// several sizes or groups keeps each bead's radius and type (a version 2
// snapshot), each within its group's sizes.
State bed_from_snapshot(const Case& c) {
  const std::string where = c.fill_bed + " (fill.bed of " + c.file + ")";
  const Snapshot bed = read_snapshot(c.fill_bed);
  if (bed.id.size() != c.original_count)
    throw InputError(where + ": holds " + std::to_string(bed.id.size()) + " beads; the case has " +
                     std::to_string(c.original_count));
  const std::size_t types = c.model.materials.count();
  std::vector<std::size_t> of_type(types, 0);
  for (std::size_t i = 0; i < bed.id.size(); ++i) {
    if (bed.type[i] >= types)
      throw InputError(where + ": holds a bead of type " + std::to_string(bed.type[i]) + "; the case has " +
                       std::to_string(types) + (types == 1 ? " type" : " groups"));
    ++of_type[bed.type[i]];
    const auto [lo, hi] = size_range(c, bed.type[i]);
    const double d = 2 * bed.radius[i];
    if (d < lo * (1 - 1e-9) || d > hi * (1 + 1e-9))
      throw InputError(where + ": holds a bead of diameter " + std::to_string(d * 1e3) + " mm where the case's " +
                       (lo == hi ? "are " + std::to_string(lo * 1e3) + " mm"
                                 : "lie in " + std::to_string(lo * 1e3) + " to " + std::to_string(hi * 1e3) + " mm"));
  }
  for (std::size_t k = 0; k < c.particles.groups.size(); ++k)
    if (of_type[k] != c.particles.groups[k].count)
      throw InputError(where + ": holds " + std::to_string(of_type[k]) + " beads of group '" +
                       c.particles.groups[k].name + "'; the case has " + std::to_string(c.particles.groups[k].count));
  if (c.coarse_grain == 1) {
    State state;
    if (!c.sized && c.particles.groups.empty())  // one size: the material's, exactly as before
      add_particles(state.particles, c.model.materials, 0, bed.position);
    else
      for (std::size_t i = 0; i < bed.id.size(); ++i) {
        const double d = 2 * bed.radius[i];
        add_particles(state.particles, c.model.materials, bed.type[i], std::span(&bed.position[i], 1),
                      std::span(&d, 1));
      }
    state.particles.velocity = bed.velocity;
    state.particles.angular_velocity = bed.angular_velocity;
    return state;
  }
  try {
    return coarse_bed_from(c.model, bed.position, bed.radius, c.particles.count);
  } catch (const std::runtime_error& e) {
    throw InputError(where + ": " + e.what());
  }
}

// Each MPI rank needs a bead of its own.
void check_rank_count(const std::string& where, std::size_t beads, int ranks) {
  if (static_cast<std::size_t>(ranks) > beads)
    throw InputError(where + ": " + std::to_string(beads) + " beads cannot be split across " + std::to_string(ranks) +
                     " MPI ranks (a rank needs a bead); launch at most " + std::to_string(beads) + " ranks");
}

RunSetup start_new(const RunOptions& options) {
  RunSetup s;
  s.run_case = load_case(options.case_file);
  check_memory_fits(s.run_case);
  for (const std::string& w : case_warnings(s.run_case)) spdlog::warn("{}: {}", options.case_file, w);
  s.out_dir = options.out_dir.empty() ? (fs::path("out") / s.run_case.name).string() : options.out_dir;
  if (!s.run_case.fill_bed.empty()) {
    s.state = bed_from_snapshot(s.run_case);
  } else {
    try {
      s.state = place_particles(s.run_case.model, s.run_case.particles);
    } catch (const std::runtime_error& e) {
      throw InputError(options.case_file + (s.run_case.particles.groups.empty() ? ": particles.count: " : ": [[particles]]: ") +
                       e.what());
    }
  }
  check_rank_count(options.case_file, s.state.particles.size(), options.ranks);  // before anything is written
  prepare_output(s.out_dir, options.force);
  // The run keeps its own copy of the case; a resume reads that copy.
  const fs::path copy = fs::path(s.out_dir) / "case.toml";
  std::error_code ec;
  fs::copy_file(options.case_file, copy, fs::copy_options::overwrite_existing, ec);
  if (ec) throw InputError(copy.string() + ": cannot copy the case: " + ec.message());
  s.case_hash = file_content_hash(copy.string());
  // The meshes travel with the run, so that --resume reads the same walls.
  if (!s.run_case.mesh_files.empty()) fs::create_directories(fs::path(s.out_dir) / "meshes", ec);
  for (const std::string& mesh : s.run_case.mesh_files) {
    const fs::path target = fs::path(s.out_dir) / "meshes" / fs::path(mesh).filename();
    fs::copy_file(mesh, target, fs::copy_options::overwrite_existing, ec);
    if (ec) throw InputError(target.string() + ": cannot copy the mesh: " + ec.message());
  }
  return s;
}

RunSetup start_resumed(const RunOptions& options) {
  if (!options.case_file.empty())
    throw InputError("--resume takes the case from " + options.resume_dir + "/case.toml; give no case file");
  RunSetup s;
  s.out_dir = options.resume_dir;
  s.resumed = true;
  const std::string case_copy = (fs::path(s.out_dir) / "case.toml").string();
  if (!fs::exists(case_copy)) throw InputError(s.out_dir + ": not a blendem run folder (no case.toml)");
  lock_folder(s.out_dir);
  CaseLoadOptions load;
  load.mesh_dir = (fs::path(s.out_dir) / "meshes").string();
  s.run_case = load_case(case_copy, load);
  check_memory_fits(s.run_case);
  s.case_hash = file_content_hash(case_copy);
  const std::string checkpoint = (fs::path(s.out_dir) / "checkpoint.bin").string();
  const std::optional<FolderRecord> record =
      read_checkpoint(checkpoint, s.case_hash, s.run_case.name_given ? s.run_case.name : "", s.state);
  // A case without a name key was named after its file, which the folder's copy is not.
  if (record && !s.run_case.name_given) s.run_case.name = record->case_name;
  // The folder's outputs must be those of the run that wrote the checkpoint,
  // up to its step (a checkpoint of version 1 has no record to compare).
  try {
    s.record = folder_record_of(s.out_dir, s.run_case, s.state);
  } catch (const std::runtime_error& e) {
    throw InputError(s.out_dir + ": cannot continue the run: " + e.what());
  }
  if (record)
    if (const std::string why = folder_mismatch(*record, s.record, s.state); !why.empty())
      throw InputError(s.out_dir + ": " + why);
  if (s.run_case.analysis.interval > 0) s.labels = read_labels((fs::path(s.out_dir) / "labels.bin").string());
  check_rank_count(checkpoint, s.state.particles.size(), options.ranks);
  try {
    resume(s.run_case.model, s.state);
  } catch (const std::invalid_argument& e) {
    throw InputError(s.out_dir + "/checkpoint.bin: does not fit the case: " + e.what());
  }
  return s;
}

void set_up_logging(const std::string& dir, bool append, bool quiet) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  // --quiet silences the terminal, not the log file.
  if (quiet) console->set_level(spdlog::level::warn);
  auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>((fs::path(dir) / "run.log").string(), !append);
  auto logger = std::make_shared<spdlog::logger>("blendem", spdlog::sinks_init_list{console, file});
  logger->set_pattern("[%Y-%m-%d %H:%M:%S] %v");
  // Each line reaches run.log as it is logged: a killed run's log says how far it got.
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(logger);
}

}  // namespace

int run_command(const RunOptions& options, RunStepper* stepper) {
  RunSetup setup;
  int threads = 0;
  try {
    if (options.resume_dir.empty() && options.case_file.empty())
      throw InputError("give a case file, or --resume DIR to continue a run");
    if (!options.resume_dir.empty() && !options.out_dir.empty())
      throw InputError("--resume continues the run in its own folder; --out cannot be given with it");
    // Before anything is read or written: a refused count leaves the folder as it was.
    threads = apply_thread_count(options.threads);
    setup = options.resume_dir.empty() ? start_new(options) : start_resumed(options);
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  }
  setup.threads = threads;
  setup.stepper = stepper;
  set_up_logging(setup.out_dir, setup.resumed, options.quiet);
  return run_loop(setup, options);
}

}  // namespace blendem
