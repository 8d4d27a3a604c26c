// The share of its cores a process got while it stepped: the CPU time of all
// its threads over the wall time and the threads (core/core_share.hpp).
#include "blendem/core/core_share.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <cstdlib>
#include <thread>

namespace blendem {
namespace {

// Keeps this thread on its core for `seconds` of wall time.
void spin(double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  volatile unsigned long long n = 0;
  while (std::chrono::steady_clock::now() < end) n = n + 1;
}

TEST(CoreShare, NothingMeasuredIsAWholeShare) { EXPECT_EQ(CoreShare(2).share(), 1.0); }

TEST(CoreShare, AStretchSpentAsleepGotNoneOfItsCore) {
  CoreShare share(1);
  share.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  share.stop();
  EXPECT_GE(share.wall_seconds(), 0.19);
  EXPECT_LT(share.share(), 0.1);
}

TEST(CoreShare, OneBusyThreadGetsItsCoreAndHalfOfTwo) {
  CoreShare one(1), two(2);
  one.start(), two.start();
  spin(0.3);
  one.stop(), two.stop();
  // Alone on a core a busy thread gets all of it (bounds that leave room for
  // a busy test machine, and still tell one core from two).
  EXPECT_GT(one.share(), 0.6);
  EXPECT_LT(one.share(), 1.05);
  EXPECT_NEAR(two.share(), one.share() / 2, 0.02);
}

TEST(CoreShare, StretchesAddUpAndTheGapsBetweenThemDoNotCount) {
  CoreShare share(1);
  // The same stretches measured here, so that what the host's other guests
  // take of the core (a busy machine) does not decide the test.
  double cpu = 0, wall = 0;
  for (int k = 0; k < 3; ++k) {
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    share.start();
    spin(0.05);
    share.stop();
    cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // not stepping: not counted
  }
  EXPECT_NEAR(share.wall_seconds(), wall, 0.01);
  EXPECT_LT(share.wall_seconds(), 0.2);  // the three gaps (0.15 s) are not in it
  EXPECT_NEAR(share.share(), cpu / wall, 0.1);
}

TEST(CoreShare, JudgedWithACoreForEachSpinningThread) {
  unsetenv("OMP_WAIT_POLICY");
  EXPECT_TRUE(core_share_judged(2, 2));
  EXPECT_FALSE(core_share_judged(3, 2));
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  EXPECT_FALSE(core_share_judged(1, 2));
  setenv("OMP_WAIT_POLICY", "active", 1);
  EXPECT_TRUE(core_share_judged(1, 2));
  unsetenv("OMP_WAIT_POLICY");
}

}  // namespace
}  // namespace blendem
