// The plan of the pair phase (pair_phase_plan.cpp): the runs of one phase add into
// disjoint particle blocks, each run is consecutive blocks, each block waits
// for exactly the last earlier writer of every particle block it adds into,
// the first writer of each zeroes it; the searched plan ends no later than
// block order's (and sooner on a bed, where block order leaves a tail of
// blocks waiting on one another); a large bed gets runs longer than a block
// that end within the slack of single blocks' plan; and the plan is a
// function of the rows alone.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>

#include "blendem/core/reduce.hpp"
#include "blendem/neighbor/cell_grid.hpp"
#include "blendem/neighbor/pair_phase_plan.hpp"
#include "blendem/neighbor/verlet_list.hpp"

namespace blendem {
namespace {

constexpr double kRadius = 0.75e-3;  // m
constexpr double kSkin = 0.15e-3;    // m

// A jittered cubic lattice of touching beads, in Morton order as a run sorts
// it: 64 000 beads, 32 blocks (side 40), or 262 144 beads, 128 blocks (64).
NeighborList bed_list(int kSide = 40) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> jitter(-0.05e-3, 0.05e-3);
  const double spacing = 2 * kRadius - 0.01e-3;
  std::vector<Vec3> x;
  for (int k = 0; k < kSide; ++k)
    for (int j = 0; j < kSide; ++j)
      for (int i = 0; i < kSide; ++i)
        x.push_back({1e-3 + i * spacing + jitter(rng), 1e-3 + j * spacing + jitter(rng),
                     1e-3 + k * spacing + jitter(rng)});
  CellGrid grid;
  const double extent = 0.064 * kSide / 40;
  grid.configure({0, 0, 0}, {extent, extent, extent}, 2 * kRadius + kSkin);
  grid.assign(x);
  std::vector<Vec3> sorted;
  for (std::uint32_t i : grid.morton_order()) sorted.push_back(x[i]);
  grid.assign(sorted);
  const std::vector<double> radius(sorted.size(), kRadius);
  NeighborList list;
  build_neighbor_list(grid, sorted, radius, kSkin, {}, SpringCarry{}, list);
  return list;
}

// Per block: the particle blocks it adds into, read off the rows.
std::vector<std::set<std::uint32_t>> writes_of(const NeighborList& list) {
  std::vector<std::set<std::uint32_t>> w(reduce_block_count(list.row_count()));
  for (std::uint32_t i = 0; i < list.row_count(); ++i) {
    w[i / kReduceBlock].insert(i / kReduceBlock);
    for (std::uint32_t k = 0; k < list.row_length[i]; ++k)
      w[i / kReduceBlock].insert(list.neighbors[list.slot(i, k)] / kReduceBlock);
  }
  return w;
}

void expect_valid_plan(const NeighborList& list) {
  const auto writes = writes_of(list);
  const std::size_t blocks = writes.size();
  std::vector<std::uint32_t> taken = list.phase_blocks;
  std::sort(taken.begin(), taken.end());
  ASSERT_EQ(taken.size(), blocks);
  for (std::size_t b = 0; b < blocks; ++b) ASSERT_EQ(taken[b], b) << "every block once";
  // Runs: consecutive blocks ascending, covering the positions; phases made of whole runs.
  const std::vector<std::uint32_t>& runs = list.run_start;
  ASSERT_GE(runs.size(), 2u);
  ASSERT_EQ(runs.front(), 0u);
  ASSERT_EQ(runs.back(), blocks);
  std::set<std::uint32_t> run_edges(runs.begin(), runs.end());
  for (std::size_t u = 0; u + 1 < runs.size(); ++u) {
    ASSERT_LT(runs[u], runs[u + 1]);
    for (std::uint32_t k = runs[u] + 1; k < runs[u + 1]; ++k)
      EXPECT_EQ(list.phase_blocks[k], list.phase_blocks[k - 1] + 1) << "run " << u << " is consecutive blocks";
  }
  for (std::uint32_t edge : list.phase_start) EXPECT_TRUE(run_edges.count(edge)) << "a phase ends inside a run";
  for (std::size_t p = 0; p < list.phase_count(); ++p) {
    std::set<std::uint32_t> seen;
    for (std::size_t u = 0; u + 1 < runs.size(); ++u) {
      if (runs[u] < list.phase_start[p] || runs[u] >= list.phase_start[p + 1]) continue;
      std::set<std::uint32_t> of_run;
      for (std::uint32_t k = runs[u]; k < runs[u + 1]; ++k)
        of_run.insert(writes[list.phase_blocks[k]].begin(), writes[list.phase_blocks[k]].end());
      for (std::uint32_t t : of_run)
        EXPECT_TRUE(seen.insert(t).second) << "phase " << p << ": two runs add into block " << t;
    }
  }
  std::vector<std::uint32_t> last(blocks, kNoRow);
  for (std::size_t k = 0; k < blocks; ++k) {
    const std::uint32_t b = list.phase_blocks[k];
    std::set<std::uint32_t> after, firsts;
    for (std::uint32_t t : writes[b]) {
      if (last[t] == kNoRow)
        firsts.insert(t);
      else
        after.insert(last[t]);
      last[t] = b;
    }
    const std::set<std::uint32_t> listed_after(list.after.begin() + list.after_start[k],
                                               list.after.begin() + list.after_start[k + 1]);
    const std::set<std::uint32_t> listed_firsts(list.firsts.begin() + list.firsts_start[k],
                                                list.firsts.begin() + list.firsts_start[k + 1]);
    EXPECT_EQ(listed_after, after) << "block " << b;
    EXPECT_EQ(listed_firsts, firsts) << "block " << b;
    EXPECT_EQ(list.after_start[k + 1] - list.after_start[k], after.size()) << "each once";
  }
}

TEST(PhasePlan, PhasesAddIntoDisjointBlocksAndEachBlockWaitsForThePreviousWriters) {
  NeighborList list = bed_list();
  ASSERT_EQ(reduce_block_count(list.row_count()), 32u);
  expect_valid_plan(list);
  plan_phases(list, 1, 1);  // block order alone
  expect_valid_plan(list);
}

std::size_t longest_run(const NeighborList& list) {
  std::size_t longest = 0;
  for (std::size_t u = 0; u + 1 < list.run_start.size(); ++u)
    longest = std::max<std::size_t>(longest, list.run_start[u + 1] - list.run_start[u]);
  return longest;
}

TEST(PhasePlan, ALargeBedIsPlannedInRunsOfBlocksThatEndWithinTheSlackOfSingleBlocks) {
  NeighborList list = bed_list(64);
  ASSERT_EQ(reduce_block_count(list.row_count()), 128u);
  expect_valid_plan(list);
  const std::size_t run = longest_run(list);
  const double in_runs[2] = {planned_makespan(list, 2), planned_makespan(list, 4)};
  plan_phases(list, kPlanTrials, 1);
  expect_valid_plan(list);
  EXPECT_EQ(longest_run(list), 1u);
  const double single[2] = {planned_makespan(list, 2), planned_makespan(list, 4)};
  std::printf("runs of %zu: planned makespan %.3f / %.3f on 2 / 4 workers, single blocks %.3f / %.3f\n", run,
              in_runs[0], in_runs[1], single[0], single[1]);
  EXPECT_GE(run, 2u);
  for (int w = 0; w < 2; ++w) EXPECT_LE(in_runs[w], single[w] + 0.04);
  // A small list keeps single blocks (too few runs to share out).
  NeighborList small = bed_list();
  EXPECT_EQ(longest_run(small), 1u);
}

TEST(PhasePlan, TheSearchedPlanEndsSoonerThanBlockOrderOnABed) {
  NeighborList list = bed_list();
  const double searched = planned_makespan(list, 2);
  plan_phases(list, 1, 1);
  const double block_order = planned_makespan(list, 2);
  // The bed's blocks at the end of the curve wait on one another in block
  // order (on the 10⁵-bead reference bed: 1.100 against 1.019).
  EXPECT_GT(block_order, 1.05);
  EXPECT_LT(searched, block_order - 0.05);
  std::printf("planned makespan on 2 threads: searched %.3f, block order %.3f\n", searched, block_order);
  EXPECT_GE(searched, 1.0);
}

TEST(PhasePlan, ThePlanIsAFunctionOfTheRowsAloneOnAnyThreadCount) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);  // built on two threads, laid out again on one
  NeighborList list = bed_list();
  const std::vector<std::uint32_t> blocks = list.phase_blocks, after = list.after, firsts = list.firsts,
                                   run_start = list.run_start;
  // The same rows laid out afresh, as a checkpoint's read gives them, and
  // planned on one thread.
  std::vector<std::uint32_t> offsets(list.row_count() + 1, 0), partner;
  std::vector<Vec3> springs;
  for (std::uint32_t i = 0; i < list.row_count(); ++i) {
    for (std::uint32_t k = 0; k < list.row_length[i]; ++k) {
      partner.push_back(list.neighbors[list.slot(i, k)]);
      springs.push_back({});
    }
    offsets[i + 1] = static_cast<std::uint32_t>(partner.size());
  }
  omp_set_num_threads(1);
  NeighborList again;
  set_rows(offsets, partner, springs, again);
  omp_set_num_threads(threads);
  EXPECT_EQ(again.phase_blocks, blocks);
  EXPECT_EQ(again.run_start, run_start);
  EXPECT_EQ(again.after, after);
  EXPECT_EQ(again.firsts, firsts);
}

}  // namespace
}  // namespace blendem
