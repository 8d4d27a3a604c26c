#include "blendem/parallel/mpi_ranks.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "blendem/integrate/guards.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/neighbor/rebuild_and_resort.hpp"
#include "blendem/parallel/mpi_support.hpp"

namespace blendem {
using namespace mpi_detail;
namespace {

// Keeps this rank's part of `split` and, from the others' ghosts, what it
// sends to whom; the ghosts it receives from each rank.
void keep_part(SplitState& split, MpiPart& part) {
  const int ranks = part.size;
  part.cut = split.cut;
  part.send_ids.assign(ranks, {});
  for (int q = 0; q < ranks; ++q) {
    if (q == part.rank) continue;
    const RankPart& other = split.ranks[q];
    const ParticleStore& p = other.state.particles;
    for (std::size_t g = 0; g < p.ghosts; ++g)
      if (other.ghost_rank[g] == static_cast<std::uint32_t>(part.rank)) part.send_ids[q].push_back(p.id[p.owned() + g]);
  }
  part.mine = std::move(split.ranks[part.rank]);
  part.receive_slots.assign(ranks, {});
  const ParticleStore& p = part.mine.state.particles;
  for (std::size_t g = 0; g < p.ghosts; ++g)
    part.receive_slots[part.mine.ghost_rank[g]].push_back(static_cast<std::uint32_t>(p.owned() + g));
}

// The send lists as local indices, after a rebuild that may have re-sorted the owned beads.
void index_sends(MpiPart& part) {
  const ParticleStore& p = part.mine.state.particles;
  std::uint32_t top = 0;
  for (std::uint32_t id : p.id) top = std::max(top, id);
  for (const auto& ids : part.send_ids)
    for (std::uint32_t id : ids) top = std::max(top, id);
  std::vector<std::uint32_t> local(top + 1, 0xFFFFFFFFu);
  for (std::size_t l = 0; l < p.owned(); ++l) local[p.id[l]] = static_cast<std::uint32_t>(l);
  part.send_index.assign(part.send_ids.size(), {});
  for (std::size_t q = 0; q < part.send_ids.size(); ++q)
    for (std::uint32_t id : part.send_ids[q]) {
      if (local[id] == 0xFFFFFFFFu) throw std::logic_error("MPI: a ghost that its owner does not hold");
      part.send_index[q].push_back(local[id]);
    }
}

// One message each way between the ranks that share ghosts: to each rank q,
// `width` vectors a bead of this rank's `out[q]`, packed by pack(l, at); from
// each, as many a bead of `in[q]`, handed to unpack(l, at) in rank order.
template <class Pack, class Unpack>
void swap_with_neighbours(MpiPart& part, const std::vector<std::vector<std::uint32_t>>& out,
                          const std::vector<std::vector<std::uint32_t>>& in, std::size_t width, int tag,
                          const char* what, Pack pack, Unpack unpack) {
  Timed timed{part.comm_seconds};
  const int ranks = part.size;
  std::vector<std::vector<Vec3>>& sent = part.scratch.ghosts_out;
  std::vector<std::vector<Vec3>>& received = part.scratch.ghosts_in;
  std::vector<MPI_Request>& requests = part.scratch.requests;
  sent.resize(ranks), received.resize(ranks), requests.clear();
  for (int q = 0; q < ranks; ++q) {
    if (in[q].empty()) continue;
    received[q].resize(width * in[q].size());
    requests.emplace_back();
    check(MPI_Irecv(received[q].data(), static_cast<int>(received[q].size() * 3), MPI_DOUBLE, q, tag, part.comm,
                    &requests.back()),
          what);
  }
  for (int q = 0; q < ranks; ++q) {
    if (out[q].empty()) continue;
    std::vector<Vec3>& o = sent[q];
    o.resize(width * out[q].size());
    for (std::size_t k = 0; k < out[q].size(); ++k) pack(out[q][k], o.data() + width * k);
    part.bytes_sent += o.size() * sizeof(Vec3);
    requests.emplace_back();
    check(MPI_Isend(o.data(), static_cast<int>(o.size() * 3), MPI_DOUBLE, q, tag, part.comm, &requests.back()), what);
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), what);
  for (int q = 0; q < ranks; ++q)
    for (std::size_t k = 0; k < in[q].size(); ++k) unpack(in[q][k], received[q].data() + width * k);
}

// Each ghost's position, velocity and spin from its owner.
void exchange_ghosts(MpiPart& part) {
  ParticleStore& p = part.mine.state.particles;
  swap_with_neighbours(
      part, part.send_index, part.receive_slots, 3, 1, "the ghosts' exchange",
      [&](std::uint32_t i, Vec3* at) { at[0] = p.position[i], at[1] = p.velocity[i], at[2] = p.angular_velocity[i]; },
      [&](std::uint32_t l, const Vec3* at) {
        p.position[l] = at[0], p.velocity[l] = at[1], p.angular_velocity[l] = at[2];
      });
}

// The force and torque that this rank's pairs put on its ghosts, to their
// owners, which add them: from rank 0 up, each rank's in its ghost order
// (return_ghost_forces's order).
void return_forces(MpiPart& part) {
  ParticleStore& p = part.mine.state.particles;
  swap_with_neighbours(
      part, part.receive_slots, part.send_index, 2, 2, "the return of the ghosts' forces",
      [&](std::uint32_t l, Vec3* at) { at[0] = p.force[l], at[1] = p.torque[l]; },
      [&](std::uint32_t i, const Vec3* at) { p.force[i] += at[0], p.torque[i] += at[1]; });
}

// Every rank's records, on every rank (`root` < 0) or on `root` alone (the
// others get none back); their summaries alone without `beads`.
std::vector<PartRecords> gather_records(MpiPart& part, int root, bool beads = true) {
  Timed timed{part.comm_seconds};
  const std::vector<char> mine = bytes_of(beads ? records_of(part.mine.state) : summary_of(part.mine.state));
  const int ranks = part.size;
  long long size = static_cast<long long>(mine.size());
  std::vector<long long> sizes(ranks);
  check(MPI_Allgather(&size, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, part.comm), "counting the parts");
  std::vector<int> counts(ranks), offsets(ranks);
  long long total = 0;
  for (int q = 0; q < ranks; ++q) {
    if (total + sizes[q] > 0x7FFFFFFF) throw std::runtime_error("MPI: the parts exceed 2 GB (a gather of the state)");
    offsets[q] = static_cast<int>(total);
    counts[q] = static_cast<int>(sizes[q]);
    total += sizes[q];
  }
  const bool here = root < 0 || root == part.rank;
  std::vector<char> all(here ? static_cast<std::size_t>(total) : 0);
  if (root < 0) {
    check(MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, all.data(), counts.data(),
                         offsets.data(), MPI_BYTE, part.comm),
          "gathering the parts");
    part.bytes_sent += mine.size() * static_cast<std::uint64_t>(ranks - 1);
  } else {
    check(MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, all.data(), counts.data(), offsets.data(),
                      MPI_BYTE, root, part.comm),
          "gathering the parts");
    if (part.rank != root) part.bytes_sent += mine.size();
  }
  std::vector<PartRecords> parts;
  if (here)
    for (int q = 0; q < ranks; ++q)
      parts.push_back(records_from(all.data() + offsets[q], all.data() + offsets[q] + counts[q]));
  return parts;
}

}  // namespace

std::vector<char> bytes_of(const PartRecords& part) {
  std::vector<char> bytes;
  const std::uint64_t counts[3] = {part.loads.size(), part.beads.size(), part.pairs.size()};
  put(bytes, &part.header, 1);
  put(bytes, counts, 3);
  put(bytes, part.loads.data(), part.loads.size());
  put(bytes, part.beads.data(), part.beads.size());
  put(bytes, part.pairs.data(), part.pairs.size());
  return bytes;
}

PartRecords records_from(const char* at, const char* end) {
  PartRecords part;
  std::uint64_t counts[3];
  take(at, end, &part.header, 1);
  take(at, end, counts, 3);
  part.loads.resize(counts[0]);
  part.beads.resize(counts[1]);
  part.pairs.resize(counts[2]);
  take(at, end, part.loads.data(), part.loads.size());
  take(at, end, part.beads.data(), part.beads.size());
  take(at, end, part.pairs.data(), part.pairs.size());
  return part;
}

MpiPart split_across(const Model& model, const State& whole, MPI_Comm comm) {
  MpiPart part;
  part.comm = comm;
  check(MPI_Comm_rank(comm, &part.rank), "MPI_Comm_rank");
  check(MPI_Comm_size(comm, &part.size), "MPI_Comm_size");
  SplitState split = split_state(model, whole, static_cast<unsigned>(part.size));
  keep_part(split, part);
  index_sends(part);
  return part;
}

void initialize_across(const Model& model, MpiPart& part) {
  initialize(model, part.mine.state);
  index_sends(part);  // the first build re-sorts
  return_forces(part);
}

RankStepOutcome step_across(const Model& model, MpiPart& part, const RankStepSettings& settings) {
  RankStepOutcome outcome;
  const double moved_here = open_step(model, part.mine.state);
  double moved = part.mine.state.particles.owned() > 0 ? moved_here : 0;  // an empty rank has no list: ∞
  exchange_ghosts(part);
  {
    Timed timed{part.comm_seconds};
    check(MPI_Allreduce(MPI_IN_PLACE, &moved, 1, MPI_DOUBLE, MPI_MAX, part.comm), "the largest displacement");
  }
  if (moved > kRebuildDisplacementFraction * model.neighbor.skin) {
    // The part's workspace is set up afresh below (a new part at a re-cut,
    // adopt's prepare at any rebuild): what the run's summary reads of it is kept.
    const WorkReport kept = report_of(part.mine.state.work);
    ++part.rebuilds;
    outcome.rebuilt = true;
    // The counts in the boxes: the cut is made again (the whole through
    // every rank) only when they have drifted apart; else the beads move
    // between neighbouring ranks alone.
    std::vector<double> counts(part.size, 0);
    const ParticleStore& p = part.mine.state.particles;
    std::size_t leaving = 0;
    for (std::size_t l = 0; l < p.owned(); ++l) {
      const unsigned to = owner_of(part.cut, p.position[l]);
      counts[to] += 1;
      leaving += to != static_cast<unsigned>(part.rank);
    }
    {
      Timed timed{part.comm_seconds};
      check(MPI_Allreduce(MPI_IN_PLACE, counts.data(), part.size, MPI_DOUBLE, MPI_SUM, part.comm), "the boxes' counts");
    }
    std::vector<std::size_t> whole_counts(counts.begin(), counts.end());
    if (imbalance(whole_counts) > settings.rebalance_above) {
      std::vector<PartRecords> parts = gather_records(part, -1);
      Timed resplit{part.resplit_seconds};
      const State whole = whole_of(parts);
      const Decomposition cut = bisect(whole.particles.position, split_domain(model, whole.particles), part.size);
      outcome.migrated = migrants(parts, whole, cut);
      SplitState split = split_state(model, whole, cut);
      keep_part(split, part);
      outcome.rebalanced = true;
    } else {
      double moving = static_cast<double>(leaving);
      {
        Timed timed{part.comm_seconds};
        check(MPI_Allreduce(MPI_IN_PLACE, &moving, 1, MPI_DOUBLE, MPI_SUM, part.comm), "the migrants' count");
      }
      outcome.migrated = static_cast<std::size_t>(moving);
      Timed resplit{part.resplit_seconds};
      rebuild_locally(model, part);
    }
    adopt(model, part.mine.state, !outcome.rebalanced);
    put_report(part.mine.state.work, kept);
  }
  step_forces(model, part.mine.state, moved);
  if (outcome.rebuilt) index_sends(part);  // the rebuild may have re-sorted
  return_forces(part);
  // The whole's deepest overlap, on which every rank counts the steps beyond the guard.
  double deepest = deepest_overlap(part.mine.state);
  {
    Timed timed{part.comm_seconds};
    check(MPI_Allreduce(MPI_IN_PLACE, &deepest, 1, MPI_DOUBLE, MPI_MAX, part.comm), "the deepest overlap");
  }
  int faulted = part.size;  // the lowest rank whose guard tripped
  std::string what;
  try {
    finish_step(model, part.mine.state, deepest);
  } catch (const StepFault& e) {
    faulted = part.rank;
    what = e.what();
  }
  {
    Timed timed{part.comm_seconds};
    check(MPI_Allreduce(MPI_IN_PLACE, &faulted, 1, MPI_INT, MPI_MIN, part.comm), "the guards");
    if (faulted < part.size) {
      // Its message on every rank: rank 0 reports it.
      long long length = static_cast<long long>(what.size());
      check(MPI_Bcast(&length, 1, MPI_LONG_LONG, faulted, part.comm), "the guard's message");
      what.resize(static_cast<std::size_t>(length));
      check(MPI_Bcast(what.data(), static_cast<int>(length), MPI_CHAR, faulted, part.comm), "the guard's message");
    }
  }
  if (faulted < part.size) throw StepFault(what);
  return outcome;
}

State gather_across(MpiPart& part) { return whole_of(gather_records(part, -1)); }

std::optional<State> gather_on_root(MpiPart& part) {
  std::vector<PartRecords> parts = gather_records(part, 0);
  if (parts.empty()) return std::nullopt;
  return whole_of(parts);
}

std::optional<State> summary_on_root(MpiPart& part) {
  std::vector<PartRecords> parts = gather_records(part, 0, false);
  if (parts.empty()) return std::nullopt;
  return whole_of(parts);
}

WorkReport report_of(const StepWorkspace& w) {
  return {w.deepest_since_look, w.deepest_of_run, w.overlap_excursions, w.longest_overlap_excursion, w.timers};
}

void put_report(StepWorkspace& w, const WorkReport& r) {
  w.deepest_since_look = r.since_look, w.deepest_of_run = r.of_run;
  w.overlap_excursions = r.excursions, w.longest_overlap_excursion = r.longest_excursion;
  w.timers = r.timers;
}

std::optional<WorkReport> work_report_on_root(MpiPart& part) {
  StepWorkspace& w = part.mine.state.work;
  const WorkReport mine = report_of(w);
  w.deepest_since_look = OverlapRecord{};
  std::vector<WorkReport> all(part.rank == 0 ? part.size : 0);
  {
    Timed timed{part.comm_seconds};
    check(MPI_Gather(&mine, sizeof mine, MPI_BYTE, all.data(), sizeof mine, MPI_BYTE, 0, part.comm),
          "gathering the ranks' reports");
  }
  if (part.rank != 0) return std::nullopt;
  WorkReport merged = all[0];
  merged.timers = PhaseTimers{};
  for (const WorkReport& r : all) {
    if (r.since_look.fraction > merged.since_look.fraction) merged.since_look = r.since_look;
    if (r.of_run.fraction > merged.of_run.fraction) merged.of_run = r.of_run;
    // Counted on the whole's deepest overlap: the same on every rank.
    merged.excursions = std::max(merged.excursions, r.excursions);
    merged.longest_excursion = std::max(merged.longest_excursion, r.longest_excursion);
    for (int k = 0; k < kPhaseCount; ++k) merged.timers.seconds[k] += r.timers.seconds[k] / part.size;
  }
  return merged;
}

std::optional<std::vector<double>> sums_on_root(MpiPart& part, const std::vector<double>& mine) {
  Timed timed{part.comm_seconds};
  std::vector<double> all(part.rank == 0 ? mine.size() * part.size : 0);
  check(MPI_Gather(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(), static_cast<int>(mine.size()),
                   MPI_DOUBLE, 0, part.comm),
        "gathering the sums");
  if (part.rank != 0) return std::nullopt;
  std::vector<double> sum(mine.size(), 0);
  for (int q = 0; q < part.size; ++q)
    for (std::size_t k = 0; k < mine.size(); ++k) sum[k] += all[q * mine.size() + k];
  return sum;
}

}  // namespace blendem
