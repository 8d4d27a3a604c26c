#pragma once
// How much of its cores a process got while it stepped.
#include <string>

namespace blendem {

// The CPU time the process (all its threads) got over the stretches it
// stepped, as a share of what `threads` threads would have had on cores of
// their own. Well below 1, other processes run on the same cores: OpenMP
// threads spin at each barrier, so a run that shares its cores slows down
// several times, not twice (README, "Threads").
class CoreShare {
 public:
  explicit CoreShare(int threads) : threads_(threads) {}
  void start();  // before a stretch of steps
  void stop();   // after it
  // The same with the clocks' readings given: s of wall time (any origin)
  // and s of CPU time of the whole process. start() and stop() read them.
  void start_at(double wall, double cpu);
  void stop_at(double wall, double cpu);
  double wall_seconds() const { return wall_; }
  double share() const;  // 1 when nothing was measured

 private:
  int threads_;
  double wall_ = 0, cpu_ = 0, wall_at_ = 0, cpu_at_ = 0;
};

// Below this share a run says that it shares its cores (alone, runs measure
// 0.98–1.01; two 2-thread runs on two cores 0.49 each).
inline constexpr double kSharedCoresBelow = 0.75;

// The process's clocks at a moment: wall time (s, any origin), CPU time of
// all its threads, and the time they waited on a run queue for a core
// (Linux's schedstat; negative where the kernel does not keep it).
struct ProcessTimes {
  double wall = 0, cpu = 0, waited = -1;
};
ProcessTimes process_times_now();

// Whether, from `a` to `b`, the threads that did not run were mostly neither
// running nor waiting for a core: the process was stopped (SIGSTOP, Ctrl-Z)
// or its machine paused, rather than sharing its cores with other processes
// (whose threads wait on the run queue). False where the wait is unknown.
bool looks_paused(const ProcessTimes& a, const ProcessTimes& b, int threads);

// Whether a run's share says anything of other processes: with a core for
// each thread (more threads than cores are warned of apart, and they sleep in
// OpenMP's waits), and threads that spin while they wait (not with
// OMP_WAIT_POLICY=passive, when they sleep whenever one waits for another;
// one thread is judged under any policy).
bool core_share_judged(int threads, int cores);

}  // namespace blendem
