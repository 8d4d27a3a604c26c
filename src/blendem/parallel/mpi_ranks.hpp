#pragma once
// One case split across MPI ranks (issue 29; built with MPI only:
// BLENDEM_WITH_MPI). Each process holds its rank's part of split_state's
// split (its own beads, then its ghosts), and the steps are step_ranks's,
// with MPI carrying what passes between the parts: each step the ghosts'
// motion from their owners and, after the pair phase, the forces on the
// ghosts back to their owners (point to point, one message a neighbouring
// rank each way, each time), and the largest displacement (all-reduce). At a
// rebuild the beads that left a rank's box go to their new owners with their
// wall slots and the springs of the pairs they evaluate, and each rank sends
// its neighbours their new ghosts (mpi_rebuild.cpp); only when the counts
// have drifted apart (RankStepSettings) does the whole go through every rank
// (all-gather), which then cut and split it alike and keep their own part.
#include <mpi.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "blendem/parallel/split_state.hpp"
#include "blendem/parallel/step_ranks.hpp"

namespace blendem {

struct MpiPart {
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0, size = 1;
  Decomposition cut;
  RankPart mine;
  // To each rank: the ids of this rank's beads that it holds as ghosts, in
  // its ghost order, and their local indices here (after each rebuild).
  std::vector<std::vector<std::uint32_t>> send_ids, send_index;
  // From each rank: the local indices of the ghosts it fills, in its order.
  std::vector<std::vector<std::uint32_t>> receive_slots;
  std::uint64_t bytes_sent = 0;  // since the split: the ghosts' motion and forces, the rebuilds' parts
  // s since the split: in MPI's calls (waiting on the others included), and
  // putting the whole together and splitting it again at the rebuilds.
  double comm_seconds = 0, resplit_seconds = 0;
  std::uint64_t rebuilds = 0;
  // The steps' and the rebuilds' scratch, kept so that no step allocates
  // and no rebuild faults its arrays in afresh.
  struct Scratch {
    std::vector<std::vector<Vec3>> ghosts_out, ghosts_in;  // per rank: the ghosts' motion, or their forces back
    std::vector<MPI_Request> requests;
    SpringCarry carry;                      // the live springs before a rebuild, by the old indices
    std::vector<std::uint32_t> old_id;      // the ids those indices had
    std::vector<std::int32_t> destination;  // by id: the rank an own bead leaves for, or −1
    std::vector<std::uint32_t> local;       // by id: a bead's index after the rebuild
    std::vector<std::uint32_t> next;        // per row: the next place in the new carry
  } scratch;
};

// A part's records as bytes and back (what the messages carry); records_from
// throws std::runtime_error on bytes too short for what they announce.
std::vector<char> bytes_of(const PartRecords& part);
PartRecords records_from(const char* at, const char* end);

// Every rank holds the same `whole` (the fill is the same everywhere); each
// keeps its part of the cut by counts into the communicator's size.
MpiPart split_across(const Model& model, const State& whole, MPI_Comm comm);

// initialize() of each rank's part.
void initialize_across(const Model& model, MpiPart& part);

// One step of every rank together (collective). A guard that trips on any
// rank throws StepFault on every rank.
RankStepOutcome step_across(const Model& model, MpiPart& part, const RankStepSettings& settings = {});

// The whole state on every rank (collective): whole_of over every rank's records.
State gather_across(MpiPart& part);
// The same on rank 0 alone (collective; the others get nothing): the outputs'.
std::optional<State> gather_on_root(MpiPart& part);
// On rank 0 (collective): a State of no beads with the whole's clock, loads
// and diagnostics (what a series row reads besides its sums).
std::optional<State> summary_on_root(MpiPart& part);
// On rank 0 (collective): each of `mine`'s numbers summed over the ranks, in
// rank order (the same sum on any thread count).
std::optional<std::vector<double>> sums_on_root(MpiPart& part, const std::vector<double>& mine);

// What a run's summary reads of the ranks' workspaces: the deepest overlap
// since the last look (each rank's then forgotten) and of the run, the
// excursions beyond the overlap guard and the longest (counted on the whole's
// deepest overlap, the same on every rank), and each phase's seconds (the
// ranks' mean).
struct WorkReport {
  OverlapRecord since_look, of_run;
  std::uint64_t excursions = 0, longest_excursion = 0;
  PhaseTimers timers;
};
// A workspace's report, and a report put back into one.
WorkReport report_of(const StepWorkspace& w);
void put_report(StepWorkspace& w, const WorkReport& r);
// On rank 0 (collective): the ranks' reports merged (of equal overlaps the
// lowest rank's).
std::optional<WorkReport> work_report_on_root(MpiPart& part);

}  // namespace blendem
