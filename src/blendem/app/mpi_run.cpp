#include "blendem/app/mpi_run.hpp"

#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "blendem/app/run_loop.hpp"
#include "blendem/app/signals.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/integrate/guards.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/parallel/mpi_ranks.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

// What rank 0 tells the others, broadcast as two words: the command and its steps.
// kAdvanceRead: the steps, then the whole to rank 0; kGather: the whole alone.
enum Command : std::uint64_t { kStart = 1, kAdvance = 2, kEnd = 3, kGather = 4, kAdvanceRead = 5 };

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

class MpiRunStepper final : public RunStepper {
 public:
  void advance(const Model& model, State& state, std::uint64_t steps, bool read) override {
    if (!part_) {
      tell(kStart);
      part_ = start_part(model, &state);
    }
    tell(read ? kAdvanceRead : kAdvance, steps);
    advance_part(model, *part_, steps);  // a guard's StepFault goes to the run loop, as in one process
    if (read)
      take_whole(state);
    else
      state.time = part_->mine.state.time, state.step = part_->mine.state.step, stale_ = true;
  }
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
  // The ranks' beads gathered into `state`.
  void take_whole(State& state) {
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
      if (command == kAdvance || command == kAdvanceRead) advance_part(*model, *part, steps);
      if (command == kAdvanceRead || command == kGather) gather_on_root(*part);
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
  if (rank == 0) {
    MpiRunStepper stepper;
    RunOptions with_ranks = options;
    MPI_Comm_size(MPI_COMM_WORLD, &with_ranks.ranks);
    try {
      code = run_command(with_ranks, &stepper);
    } catch (...) {
      tell(kEnd);  // the others are waiting for the next command
      MPI_Finalize();
      throw;
    }
    tell(kEnd);
  } else {
    code = serve(options);
  }
  MPI_Finalize();
  return code;
}

}  // namespace blendem
