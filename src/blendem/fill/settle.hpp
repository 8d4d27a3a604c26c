#pragma once
// Settling a placed bed under gravity with every body at rest (SPEC §5, step 1).
#include <cstdint>
#include <functional>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

struct FillSettings {
  bool settle = false;
  double rest_speed = 5e-3;      // m/s: at rest when the kinetic energy per bead < ½·m·rest_speed² at two checks in a row
  double max_time = 5;           // s of simulated settling before giving up
  double check_interval = 0.01;  // s between the checks of the kinetic energy
};

struct SettleReport {
  bool at_rest = false;
  double time = 0;          // s of simulated settling
  std::uint64_t steps = 0;
  double rest_speed = 0;    // m/s, √(2·E_kin / Σm) at the end
};

// Steps `state` with the model's bodies held still until the bed is at rest
// or settings.max_time has passed; then sets the clock back to t = 0 so that
// the mixing starts there. `progress` hears every check.
SettleReport settle_bed(const Model& model, State& state, const FillSettings& settings,
                        const std::function<void(const SettleReport&)>& progress = {});

}  // namespace blendem
