// One case across MPI ranks (parallel/mpi_ranks.hpp), run by ctest under
// mpiexec on 1 to 4 ranks (oversubscribed on a 2-core machine): what the
// in-process split shows (tests/parallel/split_state_test.cpp), with MPI
// carrying the ghosts and the parts. Every rank also computes the one-process
// reference itself; each check is reduced over the ranks first, so that every
// rank reaches the same verdict and no rank waits on a collective alone.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "blendem/integrate/guards.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/parallel/mpi_ranks.hpp"
#include "support/paddle_box.hpp"

namespace blendem {
namespace {

int world_size() {
  int n = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

double max_over_ranks(double x) {
  MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return x;
}

double sum_over_ranks(double x) {
  MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return x;
}

std::map<std::uint32_t, std::size_t> index_by_id(const ParticleStore& p) {
  std::map<std::uint32_t, std::size_t> at;
  for (std::size_t i = 0; i < p.size(); ++i) at[p.id[i]] = i;
  return at;
}

TEST(MpiSplit, EachRanksBeadsFeelTheForcesOfOneProcessToRoundOff) {
  const test::PaddleBox& box = test::stirred_box();
  State whole = box.state;
  initialize(box.model, whole);
  const auto at = index_by_id(whole.particles);
  double largest = 0;
  for (const Vec3& f : whole.particles.force) largest = std::max(largest, norm(f));
  MpiPart part = split_across(box.model, box.state, MPI_COMM_WORLD);
  initialize_across(box.model, part);
  const ParticleStore& p = part.mine.state.particles;
  double worst = 0;
  for (std::size_t l = 0; l < p.owned(); ++l) worst = std::max(worst, norm(p.force[l] - whole.particles.force[at.at(p.id[l])]));
  worst = max_over_ranks(worst);
  const double owned = sum_over_ranks(static_cast<double>(p.owned()));
  const double ghosts = sum_over_ranks(static_cast<double>(p.ghosts));
  EXPECT_EQ(owned, static_cast<double>(whole.particles.size()));
  if (world_size() > 1) {
    EXPECT_GT(ghosts, 100.0);
  }
  EXPECT_LE(worst, 1e-12 * largest);
  for (std::size_t k = 0; k < box.model.bodies.size(); ++k) {
    EXPECT_NEAR(sum_over_ranks(part.mine.state.loads[k].force.z), whole.loads[k].force.z, 1e-12 * largest) << k;
    EXPECT_NEAR(sum_over_ranks(part.mine.state.loads[k].torque), whole.loads[k].torque, 1e-14 * largest) << k;
  }
  if (part.rank == 0)
    std::printf("%d ranks: %.0f ghosts, worst force %.3g of the largest\n", part.size, ghosts, worst / largest);
}

TEST(MpiSplit, RanksFollowOneProcessNeverLoseABeadAndGatherToTheWhole) {
  const test::PaddleBox& box = test::stirred_box();
  double mass = 0;
  for (double im : box.state.particles.inv_mass) mass += 1 / im;
  constexpr unsigned kSteps = 400;
  State one = box.state;
  advance(box.model, one, kSteps);
  const auto at = index_by_id(one.particles);
  MpiPart part = split_across(box.model, box.state, MPI_COMM_WORLD);
  adopt(box.model, part.mine.state);  // rebuilt in the first step
  double worst_count = 0, worst_mass = 0, rebuilds = 0, migrated = 0;
  for (unsigned s = 0; s < kSteps; ++s) {
    const RankStepOutcome o = step_across(box.model, part);
    rebuilds += o.rebuilt;
    migrated += static_cast<double>(o.migrated);
    const ParticleStore& p = part.mine.state.particles;
    double m = 0;
    for (std::size_t l = 0; l < p.owned(); ++l) m += 1 / p.inv_mass[l];
    worst_count = std::max(worst_count, std::fabs(sum_over_ranks(static_cast<double>(p.owned())) -
                                                  static_cast<double>(one.particles.size())));
    worst_mass = std::max(worst_mass, std::fabs(sum_over_ranks(m) - mass));
  }
  const ParticleStore& p = part.mine.state.particles;
  double worst = 0;
  for (std::size_t l = 0; l < p.owned(); ++l)
    worst = std::max(worst, norm(p.position[l] - one.particles.position[at.at(p.id[l])]));
  worst = max_over_ranks(worst);
  const double ke = sum_over_ranks(kinetic_energy(part.mine.state));
  EXPECT_EQ(worst_count, 0.0);
  EXPECT_LE(worst_mass, 1e-12 * mass);
  EXPECT_GE(rebuilds, 2.0);
  if (world_size() > 1) {
    EXPECT_GT(migrated, 0.0);
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(ke, kinetic_energy(one), 1e-10 * kinetic_energy(one));
  // Each pair's spring on one rank alone (the one that evaluates it), the
  // ranks' together as many as one process's.
  {
    SpringCarry scratch;
    std::vector<PairRecord> mine;
    live_pairs(part.mine.state, scratch, mine);
    std::vector<std::uint64_t> keys;
    for (const PairRecord& q : mine)
      keys.push_back(std::uint64_t{std::min(q.a, q.b)} << 32 | std::max(q.a, q.b));
    int count = static_cast<int>(keys.size());
    std::vector<int> counts(part.size), at(part.size, 0);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int q = 1; q < part.size; ++q) at[q] = at[q - 1] + counts[q - 1];
    std::vector<std::uint64_t> all(static_cast<std::size_t>(at.back() + counts.back()));
    MPI_Allgatherv(keys.data(), count, MPI_UINT64_T, all.data(), counts.data(), at.data(), MPI_UINT64_T,
                   MPI_COMM_WORLD);
    std::sort(all.begin(), all.end());
    const std::size_t distinct = static_cast<std::size_t>(std::unique(all.begin(), all.end()) - all.begin());
    SpringCarry reference;
    collect_springs(one.neighbors, reference);
    EXPECT_EQ(distinct, all.size()) << "springs held on two ranks";
    EXPECT_EQ(all.size(), reference.offsets.back()) << "springs across the ranks, against one process's";
    EXPECT_GT(all.size(), 500u);
  }
  // The whole, gathered on every rank: every bead once, at its place.
  const State whole = gather_across(part);
  ASSERT_EQ(whole.particles.size(), one.particles.size());
  double gathered = 0;
  for (std::size_t i = 0; i < whole.particles.size(); ++i)
    gathered = std::max(gathered, norm(whole.particles.position[i] - one.particles.position[at.at(whole.particles.id[i])]));
  EXPECT_LT(gathered, 1e-12);
  if (part.rank == 0)
    std::printf("%d ranks: %.0f rebuilds, %.0f migrations, positions within %.3g m after %u steps, %.3g MB sent by "
                "rank 0\n",
                part.size, rebuilds, migrated, worst, kSteps, static_cast<double>(part.bytes_sent) / 1e6);
}

// A guard that trips on one rank stops every rank with that rank's message,
// which names the bead: a bead of the last rank set moving fast, and the
// limit of speed between it and the next fastest after the first step, so
// that only the last rank trips.
TEST(MpiSplit, AGuardTrippedOnOneRankStopsEveryRankWithItsMessage) {
  const test::PaddleBox& box = test::stirred_box();
  State start = box.state;
  const Decomposition cut = bisect(start.particles.position, split_domain(box.model, start.particles),
                                   static_cast<unsigned>(world_size()));
  std::size_t fast = 0;
  while (owner_of(cut, start.particles.position[fast]) != static_cast<unsigned>(world_size() - 1)) ++fast;
  start.particles.velocity[fast] = {0, 0.5, 0};  // m/s, some five times the paddle's beads
  State one = start;
  advance(box.model, one, 1);
  std::vector<std::pair<double, std::uint32_t>> speeds;
  for (std::size_t i = 0; i < one.particles.size(); ++i)
    speeds.push_back({norm(one.particles.velocity[i]), one.particles.id[i]});
  std::sort(speeds.rbegin(), speeds.rend());
  ASSERT_GT(speeds[0].first, speeds[1].first * (1 + 1e-6));
  Model model = box.model;
  model.guards.max_speed = 0.5 * (speeds[0].first + speeds[1].first);
  const std::string bead = "particle id " + std::to_string(speeds[0].second) + " ";
  MpiPart part = split_across(model, start, MPI_COMM_WORLD);
  adopt(model, part.mine.state);
  double owner = -1;
  for (std::size_t l = 0; l < part.mine.state.particles.owned(); ++l)
    if (part.mine.state.particles.id[l] == speeds[0].second) owner = part.rank;
  owner = max_over_ranks(owner);
  std::string message;
  try {
    step_across(model, part);
  } catch (const StepFault& e) {
    message = e.what();
  }
  const double named = sum_over_ranks(message.find(bead) != std::string::npos ? 1.0 : 0.0);
  EXPECT_EQ(named, static_cast<double>(part.size)) << "rank " << part.rank << ": " << message;
  EXPECT_EQ(owner, static_cast<double>(part.size - 1));
  if (part.rank == 0)
    std::printf("%d ranks: bead %u on rank %.0f tripped the speed guard; every rank says \"%.60s…\"\n", part.size,
                speeds[0].second, owner, message.c_str());
}

}  // namespace
}  // namespace blendem

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // One report: the other ranks' listeners are quiet (their failures still set their exit code).
  if (rank != 0) delete ::testing::UnitTest::GetInstance()->listeners().Release(
                     ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  const int failed = RUN_ALL_TESTS();
  int any = failed;
  MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return any;
}
