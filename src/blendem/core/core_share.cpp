#include "blendem/core/core_share.hpp"

#include <strings.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>

namespace blendem {
namespace {

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// All the process's threads together.
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The run-queue wait of every thread of the process, s (schedstat's second
// field, ns); negative where there is none to read.
double waited_now() {
  std::error_code ec;
  double ns = 0;
  bool any = false;
  for (const std::filesystem::directory_entry& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream in(task.path() / "schedstat");
    double run = 0, wait = 0;
    if (in >> run >> wait) ns += wait, any = true;
  }
  return any ? 1e-9 * ns : -1;
}

}  // namespace

ProcessTimes process_times_now() { return {wall_now(), cpu_now(), waited_now()}; }

bool looks_paused(const ProcessTimes& a, const ProcessTimes& b, int threads) {
  if (a.waited < 0 || b.waited < 0 || threads < 1) return false;
  const double not_running = (b.wall - a.wall) * threads - (b.cpu - a.cpu);
  return not_running > 0 && (b.waited - a.waited) < 0.5 * not_running;
}

void CoreShare::start() { start_at(wall_now(), cpu_now()); }

void CoreShare::stop() { stop_at(wall_now(), cpu_now()); }

void CoreShare::start_at(double wall, double cpu) { wall_at_ = wall, cpu_at_ = cpu; }

void CoreShare::stop_at(double wall, double cpu) { wall_ += wall - wall_at_, cpu_ += cpu - cpu_at_; }

double CoreShare::share() const { return wall_ > 0 && threads_ > 0 ? cpu_ / (wall_ * threads_) : 1.0; }

bool core_share_judged(int threads, int cores) {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  // One thread waits on no other, whatever the policy.
  return threads == 1 || (threads <= cores && !(policy && strcasecmp(policy, "passive") == 0));
}

}  // namespace blendem
