#include <omp.h>

#include <cstdio>
#include <string>

#include "blendem/app/commands.hpp"
#include "blendem/core/input_error.hpp"

namespace blendem {

int usable_cores() { return omp_get_num_procs(); }

void check_thread_count(int threads, const std::string& what) {
  const int cores = usable_cores();
  if (threads > kMaxThreadsPerCore * cores)
    throw InputError(what + ": more than " + std::to_string(kMaxThreadsPerCore) +
                     " threads per core (this process may run on " + std::to_string(cores) + " core" +
                     (cores == 1 ? "" : "s") + "); a run is fastest with one thread per core (--threads " +
                     std::to_string(cores) + ")");
}

int apply_thread_count(int threads) {
  if (threads > 0) {
    check_thread_count(threads, "--threads " + std::to_string(threads));
    omp_set_num_threads(threads);
  } else {
    check_thread_count(omp_get_max_threads(), "OMP_NUM_THREADS=" + std::to_string(omp_get_max_threads()));
  }
  const int used = omp_get_max_threads(), cores = usable_cores();
  // Threads beyond the cores wait on each other at every phase: a 100 000-bead
  // bed ran 25% slower on 4 threads than on 2 on a 2-core machine, and a test
  // that took 35 s alone took 307 s beside another 2-thread run.
  if (used > cores)
    std::fprintf(stderr,
                 "blendem: warning: %d threads on %d cores: the run will be slower, not faster (--threads %d)\n", used,
                 cores, cores);
  return used;
}

namespace {

// "the run's N threads got X% of their cores' time" and why.
std::string share_warning(double share, int threads, const char* why) {
  char line[480];
  std::snprintf(line, sizeof line, "the run's %d thread%s got %.0f%% of %s time%s", threads, threads == 1 ? "" : "s",
                100 * share, threads == 1 ? "its core's" : "their cores'", why);
  return line;
}

}  // namespace

std::string shared_cores_warning(double share, int threads) {
  return share_warning(share, threads,
                       ": other processes (in a virtual machine, perhaps other guests) run on the same cores, and a "
                       "run that shares its cores is several times slower than alone (run one at a time, or give "
                       "each fewer --threads so that they add up to the cores)");
}

std::string paused_warning(double share, int threads) {
  return share_warning(share, threads,
                       " and spent little of the rest waiting for a core: the process was paused (stopped by a "
                       "signal such as SIGSTOP or Ctrl-Z, or its machine was suspended), not slowed by other "
                       "processes; its results are as ever, its particle-steps/s are not the machine's");
}

}  // namespace blendem
