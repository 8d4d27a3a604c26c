#pragma once
// What the phases of the step share: a timer a phase, the particle arrays as
// the kernels see them, and the count of the blocks that every per-particle
// pass splits the particles into.
#include <chrono>
#include <cstddef>

#include "blendem/core/reduce.hpp"
#include "blendem/integrate/contact_kernels.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// Adds the time from its construction to its destruction to one phase's timer.
struct PhaseTimer {
  using Clock = std::chrono::steady_clock;
  PhaseTimers& timers;
  Phase phase;
  Clock::time_point start = Clock::now();
  ~PhaseTimer() { timers.seconds[phase] += std::chrono::duration<double>(Clock::now() - start).count(); }
};

inline ParticleView view_of(ParticleStore& p) {
  return {p.type.data(),     p.radius.data(),   p.inv_mass.data(),
          p.position.data(), p.velocity.data(), p.angular_velocity.data(),
          p.force.data(),    p.torque.data(),   p.wall_set.data(),
          p.wall_pool.data(), p.rolling_history ? p.wall_rolling.data() : nullptr};
}

// The blocks of kReduceBlock particles, as an OpenMP loop's signed count.
inline std::ptrdiff_t blocks_of(std::size_t n) { return static_cast<std::ptrdiff_t>(reduce_block_count(n)); }

}  // namespace blendem
