#pragma once
#include <nlohmann/json.hpp>

#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"
// The loop of `blendem run`: steps, outputs, checkpoints, signals, summary.
#include <cstdint>
#include <string>

#include "blendem/app/commands.hpp"
#include "blendem/integrate/state.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/io/checkpoint.hpp"

namespace blendem {

// How the loop steps the state when it is not stepped in this process alone
// (across MPI ranks: app/mpi_run.hpp). Outside the hot loops, so an interface.
// What the outputs read of the state after some steps: its clock alone, a
// series row (the clock, loads, diagnostics, kinetic energy and leaks), or the
// whole (the indices, a snapshot, the end).
enum class StepRead { clock, row, whole };
struct RowFigures {
  double kinetic_energy = 0;  // J
  std::size_t leaks = 0;
};

struct RunStepper {
  virtual ~RunStepper() = default;
  // `steps` steps. Then, as `read` asks: `state` is the whole state again,
  // for the outputs; or (StepRead::row) its clock, loads and diagnostics are
  // the whole's, and row() has the rest of a series row, each summed over
  // the ranks (its beads are the ranks'); or only its clock is.
  virtual void advance(const Model& model, State& state, std::uint64_t steps, StepRead read) = 0;
  virtual RowFigures row() const = 0;
  // Makes `state` the whole and a checkpoint's (its list built at its positions).
  virtual void before_checkpoint(const Model& model, State& state) = 0;
  virtual int ranks() const = 0;
};

struct RunSetup {
  Case run_case;
  std::string out_dir;
  State state;                  // placed (new run) or read from the checkpoint
  std::uint64_t case_hash = 0;  // of the run folder's case.toml
  bool resumed = false;
  int threads = 1;
  nlohmann::json fill;          // fill.json: the settled bed's report
  BedLabels labels;             // labels.bin: the classifications of t = 0
  FolderRecord record;          // what the folder held at the last checkpoint (a resume starts from it)
  RunStepper* stepper = nullptr;  // null: advance() in this process
};

// What the run folder `dir` holds up to the state's time: each series' rows,
// the labels, the snapshots. A resume compares it with the checkpoint's record.
FolderRecord folder_record_of(const std::string& dir, const Case& c, const State& state);
// Why the folder does not continue from `record` (one line), or "".
std::string folder_mismatch(const FolderRecord& expected, const FolderRecord& found, const State& state);

int run_loop(RunSetup& setup, const RunOptions& options);

}  // namespace blendem
