#include "blendem/app/mpi_run.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "blendem/app/mpi_watch.hpp"
#include "blendem/app/run_loop.hpp"
#include "blendem/app/signals.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/integrate/guards.hpp"
#include "blendem/integrate/leaks.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/parallel/mpi_ranks.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

// What rank 0 tells the others, broadcast as two words: the command and its steps.
// kAdvanceRead: the steps, then the whole to rank 0; kAdvanceRow: the steps,
// then a series row's sums to rank 0; kGather: the whole alone.
enum Command : std::uint64_t { kStart = 1, kAdvance = 2, kEnd = 3, kGather = 4, kAdvanceRead = 5, kAdvanceRow = 6 };

void tell(Command command, std::uint64_t steps = 0) {
  std::uint64_t words[2] = {command, steps};
  MPI_Bcast(words, 2, MPI_UINT64_T, 0, MPI_COMM_WORLD);
}

std::pair<Command, std::uint64_t> hear() {
  std::uint64_t words[2] = {0, 0};
  MPI_Bcast(words, 2, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  return {static_cast<Command>(words[0]), words[1]};
}

// The whole state from rank 0 to every rank (at the start): one part that owns every bead.
State broadcast_whole(const State* whole) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::vector<char> bytes;
  if (rank == 0) bytes = bytes_of(records_of(*whole));
  long long size = static_cast<long long>(bytes.size());
  MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  if (size > 0x7FFFFFFF) throw std::runtime_error("MPI: the state exceeds 2 GB (its broadcast at the start)");
  bytes.resize(static_cast<std::size_t>(size));
  MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
  const PartRecords records = records_from(bytes.data(), bytes.data() + bytes.size());
  return whole_of({records});
}

// Every rank's part of the whole, set up to take the next step.
MpiPart start_part(const Model& model, const State* whole_on_root) {
  const State whole = broadcast_whole(whole_on_root);
  MpiPart part = split_across(model, whole, MPI_COMM_WORLD);
  adopt(model, part.mine.state);
  return part;
}

// `steps` steps of every rank (a guard's StepFault is thrown on every rank alike).
void advance_part(const Model& model, MpiPart& part, std::uint64_t steps) {
  for (std::uint64_t s = 0; s < steps; ++s) step_across(model, part);
}

// A series row's figures of every rank, summed on rank 0 (collective): the
// kinetic energy and leaks of each rank's own beads, and a State of no beads
// with the whole's clock, loads and diagnostics.
struct RowSums {
  RowFigures figures;
  std::optional<State> summary;
};
RowSums row_sums(const Model& model, MpiPart& part) {
  const State& mine = part.mine.state;
  const std::optional<std::vector<double>> sums =
      sums_on_root(part, {kinetic_energy(mine), static_cast<double>(count_leaks(model, mine))});
  RowSums out;
  out.summary = summary_on_root(part);
  if (sums) out.figures = {(*sums)[0], static_cast<std::size_t>((*sums)[1])};
  return out;
}

class MpiRunStepper final : public RunStepper {
 public:
  void advance(const Model& model, State& state, std::uint64_t steps, StepRead read) override {
    if (!part_) {
      tell(kStart);
      part_ = start_part(model, &state);
      base_ = report_of(state.work);  // what this process's own steps (the fill's) had
    }
    tell(read == StepRead::whole ? kAdvanceRead : read == StepRead::row ? kAdvanceRow : kAdvance, steps);
    advance_part(model, *part_, steps);  // a guard's StepFault goes to the run loop, as in one process
    if (read == StepRead::whole) return take_whole(state);
    state.time = part_->mine.state.time, state.step = part_->mine.state.step, stale_ = true;
    if (read != StepRead::row) return;
    RowSums sums = row_sums(model, *part_);
    row_ = sums.figures;
    state.loads = std::move(sums.summary->loads);
    state.diagnostics = sums.summary->diagnostics;
    take_report(state);
  }
  RowFigures row() const override { return row_; }
  void before_checkpoint(const Model& model, State& state) override {
    if (!part_) return;
    if (stale_) {
      tell(kGather);
      take_whole(state);
    }
    // The gathered list holds the live pairs alone; a checkpoint's is built at its positions.
    rebuild_neighbors(model, state);
  }
  int ranks() const override {
    int n = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
  }

 private:
  // The ranks' workspaces' overlaps and timers into `state`'s, for the log and the summary.
  void take_report(State& state) {
    const WorkReport r = *work_report_on_root(*part_);
    StepWorkspace& w = state.work;
    if (r.since_look.fraction > w.deepest_since_look.fraction) w.deepest_since_look = r.since_look;
    w.deepest_of_run = r.of_run.fraction > base_.of_run.fraction ? r.of_run : base_.of_run;
    w.overlap_excursions = base_.excursions + r.excursions;
    w.longest_overlap_excursion = std::max(base_.longest_excursion, r.longest_excursion);
    for (int k = 0; k < kPhaseCount; ++k) w.timers.seconds[k] = base_.timers.seconds[k] + r.timers.seconds[k];
  }
  // The ranks' beads gathered into `state`.
  void take_whole(State& state) {
    take_report(state);
    State whole = *gather_on_root(*part_);
    state.particles = std::move(whole.particles);
    state.neighbors = std::move(whole.neighbors);
    state.loads = std::move(whole.loads);
    state.diagnostics = whole.diagnostics;
    state.time = whole.time;
    state.step = whole.step;
    state.rebuilds = whole.rebuilds;
    state.overlap_beyond_steps = whole.overlap_beyond_steps;
    stale_ = false;
  }
  std::optional<MpiPart> part_;
  bool stale_ = false;  // `state`'s beads lag the ranks'
  RowFigures row_;
  WorkReport base_;  // this process's own records before the ranks took over
};

// Ranks 1 and up: what rank 0 asks for. The case's model is read at the
// first step, after rank 0 has read it (and baked and cached its walls'
// grids, which the others then find in the cache) and filled or resumed.
int serve(const RunOptions& options) {
  install_stop_handlers();  // a signal to the job is rank 0's to act on; the others carry on until told
  std::optional<Model> model;
  std::optional<MpiPart> part;
  for (;;) {
    const auto [command, steps] = hear();
    if (command == kEnd) return kExitOk;
    try {
      if (!model) {
        apply_thread_count(options.threads);
        if (options.resume_dir.empty()) {
          model = load_case(options.case_file).model;
        } else {
          CaseLoadOptions load;
          load.mesh_dir = (fs::path(options.resume_dir) / "meshes").string();
          model = load_case((fs::path(options.resume_dir) / "case.toml").string(), load).model;
        }
      }
      if (command == kStart) part = start_part(*model, nullptr);
      if (command == kAdvance || command == kAdvanceRead || command == kAdvanceRow) advance_part(*model, *part, steps);
      if (command == kAdvanceRead || command == kGather) work_report_on_root(*part), gather_on_root(*part);
      if (command == kAdvanceRow) row_sums(*model, *part), work_report_on_root(*part);
    } catch (const StepFault&) {
      // Rank 0 has it too, and reports it.
    } catch (const std::exception& e) {
      int rank = 0;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      std::fprintf(stderr, "blendem: error: rank %d: %s\n", rank, e.what());
      MPI_Abort(MPI_COMM_WORLD, kExitFailure);
    }
  }
}

}  // namespace

int run_across_ranks(const RunOptions& options) {
  MPI_Init(nullptr, nullptr);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int code = kExitOk;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string folder = options.resume_dir.empty() ? options.out_dir : options.resume_dir;
  RankWatch watch("mpirun -np " + std::to_string(size) + " blendem run --resume " +
                  (folder.empty() ? std::string("OUT") : folder));
  if (rank == 0) {
    MpiRunStepper stepper;
    RunOptions with_ranks = options;
    with_ranks.ranks = size;
    try {
      code = run_command(with_ranks, &stepper);
    } catch (...) {
      watch.stop();
      tell(kEnd);  // the others are waiting for the next command
      MPI_Finalize();
      throw;
    }
    watch.stop();
    tell(kEnd);
  } else {
    code = serve(options);
  }
  MPI_Finalize();
  return code;
}

}  // namespace blendem
