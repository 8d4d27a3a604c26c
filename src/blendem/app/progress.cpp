#include "blendem/app/progress.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace blendem {

Progress::Progress(double end_time, std::size_t particles, double log_interval_s, bool quiet)
    : end_time_(end_time), particles_(particles), log_interval_(log_interval_s), quiet_(quiet),
      terminal_(::isatty(STDERR_FILENO) == 1) {}

std::string Progress::line(double sim_time, std::uint64_t steps, std::size_t leaks) const {
  const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = wall > 0 ? (steps - first_steps_) / wall : 0;
  const double fraction = end_time_ > 0 ? std::min(1.0, sim_time / end_time_) : 1;
  const double eta = fraction > 0 ? wall * (1 - fraction) / fraction : 0;
  char buf[256];
  std::snprintf(buf, sizeof buf, "t = %.4f / %.4f s (%5.1f%%)  %.0f steps/s  %.3g particle-steps/s  leaks %zu  ETA %.0f s",
                sim_time, end_time_, 100 * fraction, rate, rate * particles_, leaks, eta);
  return buf;
}

void Progress::update(double sim_time, std::uint64_t steps, std::size_t leaks, bool force) {
  if (quiet_) return;
  if (!started_) {
    started_ = true;
    first_steps_ = steps;
    start_ = last_print_ = Clock::now();
    return;
  }
  const double since = std::chrono::duration<double>(Clock::now() - last_print_).count();
  if (terminal_) {
    if (!force && since < 0.25) return;
    const std::string text = line(sim_time, steps, leaks);
    const int width = 28;
    const int filled = static_cast<int>(width * std::min(1.0, end_time_ > 0 ? sim_time / end_time_ : 1.0));
    std::fprintf(stderr, "\r[%s%s] %s\033[K", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), text.c_str());
    std::fflush(stderr);
    printed_live_ = true;
  } else {
    if (!force && since < log_interval_) return;
    spdlog::info("{}", line(sim_time, steps, leaks));
  }
  last_print_ = Clock::now();
}

void Progress::finish() {
  if (printed_live_) std::fprintf(stderr, "\n");
}

}  // namespace blendem
