#include "blendem/neighbor/pair_phase_plan.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "blendem/core/reduce.hpp"

namespace blendem {

namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;
constexpr int kColours = 64;  // a run that finds none free gets a phase of its own after them
// The run lengths tried, in blocks; a run length is tried only on lists of at
// least kRunsAtLeast runs of it.
constexpr std::size_t kPlanRuns[] = {1, 2, 4, 8, kPlanRunMax};
constexpr std::size_t kRunsAtLeast = 16;
// How much longer (in units of the ideal) a plan of longer runs may take on
// two and on four workers than the best of single blocks, for its cache.
constexpr double kRunSlack = 0.04;

// What the plan needs of the list: per block, the particle blocks it adds
// into (its own first, then its partners' blocks ascending, each once) and
// its cost.
struct BlockWrites {
  std::vector<std::uint32_t> start;   // blocks + 1 offsets into `blocks`
  std::vector<std::uint32_t> blocks;  // the particle blocks each block adds into
  std::vector<double> cost;           // the block's listed pairs, + 1
  double total = 0;
  std::size_t targets = 0;            // particle blocks (the list's blocks)
  std::size_t count() const { return cost.size(); }
};

BlockWrites block_writes(const NeighborList& list) {
  constexpr std::size_t kBlockSlices = kReduceBlock / kSliceRows;
  BlockWrites g;
  const std::size_t n = list.row_count(), blocks = reduce_block_count(n);
  std::vector<std::vector<std::uint32_t>> writes(blocks);
  g.cost.assign(blocks, 1.0);
#pragma omp parallel
  {
    std::vector<std::uint32_t> seen(blocks, kNone);
#pragma omp for schedule(dynamic, 4)
    for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(blocks); ++b) {
      std::vector<std::uint32_t>& w = writes[b];
      w.assign(1, static_cast<std::uint32_t>(b));
      seen[b] = static_cast<std::uint32_t>(b);
      const std::size_t first = b * kReduceBlock, end = std::min(n, first + kReduceBlock);
      for (std::size_t i = first; i < end; ++i) g.cost[b] += list.row_length[i];
      // The slots in storage order (padding lists the row itself: its own
      // block), then sorted, so that the plan does not depend on the layout.
      const std::size_t s_end = std::min(list.slice_count(), (b + 1) * kBlockSlices);
      for (std::size_t s = b * kBlockSlices; s < s_end; ++s)
        for (std::uint32_t e = list.slice_start[s]; e < list.slice_start[s + 1]; ++e) {
          const std::uint32_t t = static_cast<std::uint32_t>(list.neighbors[e] / kReduceBlock);
          if (seen[t] == static_cast<std::uint32_t>(b)) continue;
          seen[t] = static_cast<std::uint32_t>(b);
          w.push_back(t);
        }
      std::sort(w.begin() + 1, w.end());
    }
  }
  g.start.assign(1, 0);
  for (const auto& w : writes) {
    g.blocks.insert(g.blocks.end(), w.begin(), w.end());
    g.start.push_back(static_cast<std::uint32_t>(g.blocks.size()));
  }
  for (double c : g.cost) g.total += c;
  g.targets = blocks;
  return g;
}

// The same for runs of `run` consecutive blocks: each run adds into the
// particle blocks its blocks add into.
BlockWrites runs_of(const BlockWrites& g, std::size_t run) {
  BlockWrites r;
  const std::size_t runs = (g.count() + run - 1) / run;
  r.targets = g.targets;
  r.start.assign(1, 0);
  r.cost.assign(runs, 0);
  std::vector<std::uint32_t> seen(g.targets, kNone);
  for (std::size_t u = 0; u < runs; ++u) {
    const std::size_t from = r.blocks.size();
    for (std::size_t b = u * run; b < std::min(g.count(), (u + 1) * run); ++b) {
      r.cost[u] += g.cost[b];
      for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e)
        if (seen[g.blocks[e]] != u) seen[g.blocks[e]] = static_cast<std::uint32_t>(u), r.blocks.push_back(g.blocks[e]);
    }
    std::sort(r.blocks.begin() + static_cast<std::ptrdiff_t>(from), r.blocks.end());
    r.start.push_back(static_cast<std::uint32_t>(r.blocks.size()));
  }
  r.total = g.total;
  return r;
}

// Per block: how many other blocks add into a particle block it adds into.
std::vector<std::uint32_t> conflict_degree(const BlockWrites& g) {
  const std::size_t blocks = g.count();
  std::vector<std::uint32_t> writer_start(g.targets + 1, 0), writers(g.blocks.size());
  for (std::uint32_t t : g.blocks) ++writer_start[t + 1];
  for (std::size_t t = 0; t < g.targets; ++t) writer_start[t + 1] += writer_start[t];
  std::vector<std::uint32_t> at(writer_start.begin(), writer_start.end() - 1);
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e) writers[at[g.blocks[e]]++] = static_cast<std::uint32_t>(b);
  std::vector<std::uint32_t> degree(blocks, 0), stamp(blocks, kNone);
  for (std::size_t b = 0; b < blocks; ++b) {
    stamp[b] = static_cast<std::uint32_t>(b);
    for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e)
      for (std::uint32_t w = writer_start[g.blocks[e]]; w < writer_start[g.blocks[e] + 1]; ++w)
        if (stamp[writers[w]] != b) stamp[writers[w]] = static_cast<std::uint32_t>(b), ++degree[b];
  }
  return degree;
}

// Greedy colouring of the runs of `run` blocks (r: runs_of), taken in
// `order`: each gets the lowest colour that no run sharing a particle block
// with it holds yet. Then the phase order: colour by colour, runs ascending
// within a colour, each run's blocks in block order; a run without a colour
// last, each a phase of its own. With runs of one block, the blocks' own
// colouring.
void phases_in_order(const BlockWrites& r, std::size_t run, std::size_t blocks,
                     const std::vector<std::uint32_t>& order, std::vector<std::uint64_t>& used,
                     std::vector<int>& colour, std::vector<std::uint32_t>& phase_blocks,
                     std::vector<std::uint32_t>& phase_start, std::vector<std::uint32_t>& run_start) {
  const std::size_t runs = r.count();
  used.assign(r.targets, 0);
  colour.assign(runs, kColours);
  int colours = 0;
  for (std::uint32_t u : order) {
    std::uint64_t taken = 0;
    for (std::uint32_t e = r.start[u]; e < r.start[u + 1]; ++e) taken |= used[r.blocks[e]];
    const int c = taken == ~std::uint64_t{0} ? kColours : std::countr_one(taken);
    colour[u] = c;
    if (c == kColours) continue;
    colours = std::max(colours, c + 1);
    for (std::uint32_t e = r.start[u]; e < r.start[u + 1]; ++e) used[r.blocks[e]] |= std::uint64_t{1} << c;
  }
  phase_start.assign(1, 0);
  run_start.assign(1, 0);
  phase_blocks.clear();
  auto put = [&](std::size_t u) {
    for (std::size_t b = u * run; b < std::min(blocks, (u + 1) * run); ++b)
      phase_blocks.push_back(static_cast<std::uint32_t>(b));
    run_start.push_back(static_cast<std::uint32_t>(phase_blocks.size()));
  };
  for (int c = 0; c < colours; ++c) {
    for (std::size_t u = 0; u < runs; ++u)
      if (colour[u] == c) put(u);
    phase_start.push_back(static_cast<std::uint32_t>(phase_blocks.size()));
  }
  for (std::size_t u = 0; u < runs; ++u)
    if (colour[u] == kColours) {
      put(u);
      phase_start.push_back(static_cast<std::uint32_t>(phase_blocks.size()));
    }
}

// pair_forces' schedule played out: the runs claimed in phase order by
// whichever worker is free first, which then takes the run's blocks in turn,
// each started once the last earlier writer of every particle block it adds
// into is done. In units of total / workers.
double makespan(const BlockWrites& g, const std::vector<std::uint32_t>& phase_blocks,
                const std::vector<std::uint32_t>& run_start, unsigned workers,
                std::vector<std::uint32_t>& last_writer, std::vector<double>& finish) {
  last_writer.assign(g.count(), kNone);
  finish.assign(g.count(), 0);
  std::vector<double> free(workers, 0);
  double end = 0;
  for (std::size_t u = 0; u + 1 < run_start.size(); ++u) {
    const auto w = std::min_element(free.begin(), free.end());
    for (std::uint32_t k = run_start[u]; k < run_start[u + 1]; ++k) {
      const std::uint32_t b = phase_blocks[k];
      double start = *w;
      for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e)
        if (last_writer[g.blocks[e]] != kNone) start = std::max(start, finish[last_writer[g.blocks[e]]]);
      for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e) last_writer[g.blocks[e]] = b;
      finish[b] = *w = start + g.cost[b];
      end = std::max(end, finish[b]);
    }
  }
  return g.total > 0 ? end / (g.total / workers) : 1.0;
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

void plan_phases(NeighborList& list, unsigned max_trials, std::size_t max_run) {
  const BlockWrites g = block_writes(list);
  const std::size_t blocks = g.count();
  // The colouring orders tried: block order; most conflicted first (which
  // leaves fewer blocks that must wait for one another at the end); and that
  // order with a few blocks swapped, a fixed sequence. The one whose schedule
  // ends soonest is kept. Trials cost about as much as the list's writes
  // each, so a large list, whose phases hold many blocks anyway, tries fewer.
  // The same over runs of consecutive blocks (kPlanRuns), which one thread
  // takes in block order: the longest run whose schedule ends within
  // kRunSlack of the single blocks' is kept (a run's blocks are neighbours
  // on the curve, so each finds much of the next one's data in the cache).
  const std::size_t work = g.blocks.size() + blocks + 1;
  const unsigned trials = static_cast<unsigned>(std::clamp<std::size_t>((std::size_t{1} << 21) / work, 2, kPlanTrials));
  std::vector<std::uint64_t> used;
  std::vector<int> colour;
  std::vector<std::uint32_t> order, by_index, by_degree, phase_blocks, phase_start, run_start, last_writer;
  std::vector<double> finish;
  double single_blocks[3] = {0, 0, 0};  // the single blocks' best plan: makespan on 2, 4 and 8 workers
  for (const std::size_t run : kPlanRuns) {
    if (run > max_run || (run > 1 && blocks < kRunsAtLeast * run)) break;
    const BlockWrites r = run == 1 ? g : runs_of(g, run);
    const std::size_t runs = r.count();
    by_index.resize(runs);
    for (std::size_t u = 0; u < runs; ++u) by_index[u] = static_cast<std::uint32_t>(u);
    const std::vector<std::uint32_t> degree = conflict_degree(r);
    by_degree = by_index;
    std::stable_sort(by_degree.begin(), by_degree.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return degree[a] > degree[b]; });
    double best = 0, best_span[3] = {0, 0, 0};
    std::vector<std::uint32_t> best_blocks, best_phases, best_runs;
    for (unsigned trial = 0; trial < std::min(trials, max_trials); ++trial) {
      order = trial == 0 ? by_index : by_degree;
      for (unsigned q = 0; trial >= 2 && q < 3 && runs > 1; ++q)
        std::swap(order[splitmix64(8 * trial + 2 * q) % runs], order[splitmix64(8 * trial + 2 * q + 1) % runs]);
      phases_in_order(r, run, blocks, order, used, colour, phase_blocks, phase_start, run_start);
      const double span[3] = {makespan(g, phase_blocks, run_start, 2, last_writer, finish),
                              makespan(g, phase_blocks, run_start, 4, last_writer, finish),
                              makespan(g, phase_blocks, run_start, 8, last_writer, finish)};
      // Two threads are what the plan is tuned for (the machine of
      // BENCHMARKS.md); four and eight weigh a hundredth, enough to break
      // near-ties in their favour.
      const double score = span[0] + 0.01 * (span[1] + span[2]);
      if (trial == 0 || score < best) {
        best = score;
        std::copy(span, span + 3, best_span);
        best_blocks = phase_blocks, best_phases = phase_start, best_runs = run_start;
      }
    }
    if (run == 1) std::copy(best_span, best_span + 3, single_blocks);
    if (run == 1 || (best_span[0] <= single_blocks[0] + kRunSlack && best_span[1] <= single_blocks[1] + kRunSlack)) {
      list.phase_blocks = best_blocks;
      list.phase_start = best_phases;
      list.run_start = best_runs;
    }
  }
  // The hand-over: in phase order, each block waits for the previous writer
  // of each block it adds into. Every particle block then takes its writers
  // in phase order, as the phases would give, without waiting for a whole
  // phase to end. The first writer of a particle block zeroes its forces, so
  // that no pass of its own is needed and the lines are written by the
  // thread about to use them.
  last_writer.assign(blocks, kNone);
  list.after_start.assign(1, 0);
  list.after.clear();
  list.firsts_start.assign(1, 0);
  list.firsts.clear();
  for (std::uint32_t b : list.phase_blocks) {
    for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e) {
      const std::uint32_t t = g.blocks[e], w = last_writer[t];
      if (w == kNone)
        list.firsts.push_back(t);
      else if (std::find(list.after.begin() + list.after_start.back(), list.after.end(), w) == list.after.end())
        list.after.push_back(w);
      last_writer[t] = b;
    }
    list.after_start.push_back(static_cast<std::uint32_t>(list.after.size()));
    list.firsts_start.push_back(static_cast<std::uint32_t>(list.firsts.size()));
  }
}

double planned_makespan(const NeighborList& list, unsigned workers) {
  const BlockWrites g = block_writes(list);
  std::vector<std::uint32_t> last_writer;
  std::vector<double> finish;
  return makespan(g, list.phase_blocks, list.run_start, workers, last_writer, finish);
}

}  // namespace blendem
