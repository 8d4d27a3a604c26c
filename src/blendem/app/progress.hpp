#pragma once
// Progress of a run: a live line on a terminal, or one log line at a steady
// wall-clock interval when the output is not a terminal; nothing with --quiet.
#include <chrono>
#include <cstddef>
#include <string>

namespace blendem {

class Progress {
 public:
  Progress(double end_time, std::size_t particles, double log_interval_s, bool quiet);
  // Called often; prints at most a few times a second on a terminal.
  void update(double sim_time, std::uint64_t steps, std::size_t leaks, bool force = false);
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string line(double sim_time, std::uint64_t steps, std::size_t leaks) const;
  double end_time_;
  std::size_t particles_;
  double log_interval_;
  bool quiet_, terminal_;
  Clock::time_point start_ = Clock::now(), last_print_ = Clock::now();
  std::uint64_t first_steps_ = 0;
  bool started_ = false, printed_live_ = false;
};

}  // namespace blendem
