#include "blendem/core/core_share.hpp"

#include <strings.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>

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

}  // namespace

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
