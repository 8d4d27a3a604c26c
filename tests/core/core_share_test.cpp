// The share of its cores a process got while it stepped: the CPU time of all
// its threads over the wall time and the threads (core/core_share.hpp).
#include "blendem/core/core_share.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

namespace blendem {
namespace {

TEST(CoreShare, NothingMeasuredIsAWholeShare) { EXPECT_EQ(CoreShare(2).share(), 1.0); }

// The arithmetic, on clock readings given by the test: CPU time over wall
// time and threads, summed over the stretches, the gaps between them not
// counted. (Measured shares depend on what else the machine runs: the tests
// here do not read the clocks, but for a sleeping thread's, which no load can
// make large.)
TEST(CoreShare, TheShareIsTheStretchesCpuTimeOverTheirWallTimeAndThreads) {
  CoreShare one(1), two(2);
  one.start_at(10.0, 3.0), two.start_at(10.0, 3.0);
  one.stop_at(10.5, 3.5), two.stop_at(10.5, 3.5);  // one thread busy for 0.5 s
  EXPECT_DOUBLE_EQ(one.wall_seconds(), 0.5);
  EXPECT_DOUBLE_EQ(one.share(), 1.0);
  EXPECT_DOUBLE_EQ(two.share(), 0.5);
}

TEST(CoreShare, StretchesAddUpAndTheGapsBetweenThemDoNotCount) {
  CoreShare share(2);
  // Three stretches of 0.25 s with 0.4, 0.5 and 0.1 s of CPU time; in the
  // gaps (1 s each) the process burns 7 s of CPU time that must not count.
  double wall = 100, cpu = 50;
  const double used[3] = {0.4, 0.5, 0.1};
  for (double u : used) {
    share.start_at(wall, cpu);
    wall += 0.25, cpu += u;
    share.stop_at(wall, cpu);
    wall += 1.0, cpu += 7.0;
  }
  EXPECT_DOUBLE_EQ(share.wall_seconds(), 0.75);
  EXPECT_NEAR(share.share(), 1.0 / (0.75 * 2), 1e-12);
}

TEST(CoreShare, AStretchSpentAsleepGotNoneOfItsCore) {
  CoreShare share(1);
  share.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  share.stop();
  EXPECT_GE(share.wall_seconds(), 0.19);
  EXPECT_LT(share.share(), 0.1);
}

TEST(CoreShare, JudgedWithACoreForEachSpinningThreadOrOnOneThread) {
  const char* was = std::getenv("OMP_WAIT_POLICY");
  const std::string saved = was ? was : "";
  unsetenv("OMP_WAIT_POLICY");
  EXPECT_TRUE(core_share_judged(2, 2));
  EXPECT_FALSE(core_share_judged(3, 2));
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  EXPECT_FALSE(core_share_judged(2, 2));
  EXPECT_TRUE(core_share_judged(1, 2));  // one thread waits on no other
  setenv("OMP_WAIT_POLICY", "active", 1);
  EXPECT_TRUE(core_share_judged(2, 2));
  if (was) setenv("OMP_WAIT_POLICY", saved.c_str(), 1);
  else unsetenv("OMP_WAIT_POLICY");
}

// Threads that did not run either waited for a core (shared) or did neither
// (the process was stopped): told apart by the run-queue wait, on readings
// given by the test.
TEST(CoreShare, APauseIsTimeTheThreadsNeitherRanNorWaitedFor) {
  const ProcessTimes start{100, 10, 5};
  // 10 s of wall, one thread: 2 s run, 7.5 s waiting for a core: shared.
  EXPECT_FALSE(looks_paused(start, {110, 12, 12.5}, 1));
  // 2 s run, 0.5 s waiting, the rest stopped: paused.
  EXPECT_TRUE(looks_paused(start, {110, 12, 5.5}, 1));
  // Two threads, 10 s: 4 s run, 14 s of the 16 s not run spent waiting: shared.
  EXPECT_FALSE(looks_paused(start, {110, 14, 19}, 2));
  // A process that ran the whole time was neither.
  EXPECT_FALSE(looks_paused(start, {110, 20, 5}, 1));
  // Without the kernel's wait figures nothing is said of a pause.
  EXPECT_FALSE(looks_paused({100, 10, -1}, {110, 12, -1}, 1));
}

TEST(CoreShare, TheRunQueueWaitIsReadWhereTheKernelKeepsIt) {
  const ProcessTimes now = process_times_now();
  EXPECT_GT(now.cpu, 0.0);
  // Debian's kernels keep schedstat; a process has waited zero or more seconds.
  EXPECT_GE(now.waited, 0.0);
}

}  // namespace
}  // namespace blendem
