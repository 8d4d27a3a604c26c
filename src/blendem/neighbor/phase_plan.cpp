#include "blendem/neighbor/phase_plan.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "blendem/core/reduce.hpp"

namespace blendem {

namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;
constexpr int kColours = 64;  // a block that finds none free gets a phase of its own after them

// What the plan needs of the list: per block, the particle blocks it adds
// into (its own first, then its partners' blocks ascending, each once) and
// its cost.
struct BlockWrites {
  std::vector<std::uint32_t> start;   // blocks + 1 offsets into `blocks`
  std::vector<std::uint32_t> blocks;  // the particle blocks each block adds into
  std::vector<double> cost;           // the block's listed pairs, + 1
  double total = 0;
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
  return g;
}

// Per block: how many other blocks add into a particle block it adds into.
std::vector<std::uint32_t> conflict_degree(const BlockWrites& g) {
  const std::size_t blocks = g.count();
  std::vector<std::uint32_t> writer_start(blocks + 1, 0), writers(g.blocks.size());
  for (std::uint32_t t : g.blocks) ++writer_start[t + 1];
  for (std::size_t t = 0; t < blocks; ++t) writer_start[t + 1] += writer_start[t];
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

// Greedy colouring, the blocks taken in `order`: each gets the lowest colour
// that no block sharing a particle block with it holds yet. Then the phase
// order: colour by colour, blocks ascending within a colour; a block without
// a colour last, each a phase of its own.
void phases_in_order(const BlockWrites& g, const std::vector<std::uint32_t>& order, std::vector<std::uint64_t>& used,
                     std::vector<int>& colour, std::vector<std::uint32_t>& phase_blocks,
                     std::vector<std::uint32_t>& phase_start) {
  const std::size_t blocks = g.count();
  used.assign(blocks, 0);
  colour.assign(blocks, kColours);
  int colours = 0;
  for (std::uint32_t b : order) {
    std::uint64_t taken = 0;
    for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e) taken |= used[g.blocks[e]];
    const int c = taken == ~std::uint64_t{0} ? kColours : std::countr_one(taken);
    colour[b] = c;
    if (c == kColours) continue;
    colours = std::max(colours, c + 1);
    for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e) used[g.blocks[e]] |= std::uint64_t{1} << c;
  }
  phase_start.assign(1, 0);
  phase_blocks.clear();
  for (int c = 0; c < colours; ++c) {
    for (std::size_t b = 0; b < blocks; ++b)
      if (colour[b] == c) phase_blocks.push_back(static_cast<std::uint32_t>(b));
    phase_start.push_back(static_cast<std::uint32_t>(phase_blocks.size()));
  }
  for (std::size_t b = 0; b < blocks; ++b)
    if (colour[b] == kColours) {
      phase_blocks.push_back(static_cast<std::uint32_t>(b));
      phase_start.push_back(static_cast<std::uint32_t>(phase_blocks.size()));
    }
}

// pair_forces' schedule played out: the blocks claimed in phase order by
// whichever worker is free first, each started once the last earlier writer
// of every particle block it adds into is done. In units of total / workers.
double makespan(const BlockWrites& g, const std::vector<std::uint32_t>& phase_blocks, unsigned workers,
                std::vector<std::uint32_t>& last_writer, std::vector<double>& finish) {
  last_writer.assign(g.count(), kNone);
  finish.assign(g.count(), 0);
  std::vector<double> free(workers, 0);
  double end = 0;
  for (std::uint32_t b : phase_blocks) {
    const auto w = std::min_element(free.begin(), free.end());
    double start = *w;
    for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e)
      if (last_writer[g.blocks[e]] != kNone) start = std::max(start, finish[last_writer[g.blocks[e]]]);
    for (std::uint32_t e = g.start[b]; e < g.start[b + 1]; ++e) last_writer[g.blocks[e]] = b;
    finish[b] = *w = start + g.cost[b];
    end = std::max(end, finish[b]);
  }
  return g.total > 0 ? end / (g.total / workers) : 1.0;
}

// Two threads are what the plan is tuned for (the machine of BENCHMARKS.md);
// four and eight weigh a hundredth, enough to break near-ties in their favour.
double plan_score(const BlockWrites& g, const std::vector<std::uint32_t>& phase_blocks,
                  std::vector<std::uint32_t>& last_writer, std::vector<double>& finish) {
  return makespan(g, phase_blocks, 2, last_writer, finish) +
         0.01 * (makespan(g, phase_blocks, 4, last_writer, finish) + makespan(g, phase_blocks, 8, last_writer, finish));
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

void plan_phases(NeighborList& list, unsigned max_trials) {
  const BlockWrites g = block_writes(list);
  const std::size_t blocks = g.count();
  // The colouring orders tried: block order; most conflicted first (which
  // leaves fewer blocks that must wait for one another at the end); and that
  // order with a few blocks swapped, a fixed sequence. The one whose schedule
  // ends soonest is kept. Trials cost about as much as the list's writes
  // each, so a large list, whose phases hold many blocks anyway, tries fewer.
  const std::size_t work = g.blocks.size() + blocks + 1;
  const unsigned trials = static_cast<unsigned>(std::clamp<std::size_t>((std::size_t{1} << 21) / work, 2, kPlanTrials));
  std::vector<std::uint32_t> by_index(blocks), by_degree;
  for (std::size_t b = 0; b < blocks; ++b) by_index[b] = static_cast<std::uint32_t>(b);
  const std::vector<std::uint32_t> degree = conflict_degree(g);
  by_degree = by_index;
  std::stable_sort(by_degree.begin(), by_degree.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return degree[a] > degree[b]; });
  std::vector<std::uint64_t> used;
  std::vector<int> colour;
  std::vector<std::uint32_t> order, phase_blocks, phase_start, last_writer;
  std::vector<double> finish;
  double best = 0;
  for (unsigned trial = 0; trial < std::min(trials, max_trials); ++trial) {
    order = trial == 0 ? by_index : by_degree;
    for (unsigned q = 0; trial >= 2 && q < 3 && blocks > 1; ++q)
      std::swap(order[splitmix64(8 * trial + 2 * q) % blocks], order[splitmix64(8 * trial + 2 * q + 1) % blocks]);
    phases_in_order(g, order, used, colour, phase_blocks, phase_start);
    const double score = plan_score(g, phase_blocks, last_writer, finish);
    if (trial == 0 || score < best) {
      best = score;
      list.phase_blocks = phase_blocks;
      list.phase_start = phase_start;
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
  return makespan(g, list.phase_blocks, workers, last_writer, finish);
}

}  // namespace blendem
