#include "blendem/fill/settle.hpp"

#include <algorithm>
#include <cmath>

#include "blendem/integrate/step.hpp"

namespace blendem {

SettleReport settle_bed(const Model& model, State& state, const FillSettings& settings,
                        const std::function<void(const SettleReport&)>& progress) {
  Model still = model;  // the grids are shared, not copied
  for (Body& b : still.bodies) b.motion.enabled = false;
  double total_mass = 0;
  for (double inv : state.particles.inv_mass) total_mass += 1.0 / inv;
  const auto check_every = std::max<std::uint64_t>(1, std::llround(settings.check_interval / model.time_step));
  const auto max_steps = static_cast<std::uint64_t>(std::llround(settings.max_time / model.time_step));
  initialize(still, state);
  SettleReport r;
  int quiet_checks = 0;  // at rest at two checks in a row, not at one lull
  while (r.steps < max_steps) {
    // Up to the next check in one call (nothing reads the state between).
    const std::uint64_t ahead = std::min(check_every - r.steps % check_every, max_steps - r.steps);
    advance(still, state, ahead);
    r.steps += ahead;
    if (r.steps % check_every != 0) continue;
    r.time = state.time;
    r.rest_speed = std::sqrt(2 * kinetic_energy(state) / total_mass);
    quiet_checks = r.rest_speed < settings.rest_speed ? quiet_checks + 1 : 0;
    r.at_rest = quiet_checks >= 2;
    if (progress) progress(r);
    if (r.at_rest) break;
  }
  r.time = state.time;
  state.step = 0;
  state.time = 0;
  state.overlap_beyond_steps = 0;  // the run's guard counts from its own start
  state.work.initialized = false;  // the run's own initialize() sets up its forces at t = 0
  return r;
}

}  // namespace blendem
