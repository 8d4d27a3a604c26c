#include "blendem/integrate/step.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "blendem/core/reduce.hpp"
#include "blendem/integrate/guards.hpp"
#include "blendem/integrate/kicks.hpp"
#include "blendem/integrate/pair_phase.hpp"
#include "blendem/integrate/phase_support.hpp"
#include "blendem/integrate/wall_cull.hpp"
#include "blendem/integrate/wall_phase.hpp"
#include "blendem/neighbor/rebuild_and_resort.hpp"

namespace blendem {
namespace {

// Runs `phase_body` with its time added to the phase's timer.
template <class F>
auto timed(State& state, Phase phase, F phase_body) {
  PhaseTimer t{state.work.timers, phase};
  return phase_body();
}

// Each body's pose at the state's time, in closed form from its motion (no
// accumulated angle).
void update_poses(const Model& model, State& state) {
  std::vector<BodyPose>& poses = state.work.poses;
  poses.resize(model.bodies.size());
  for (std::size_t b = 0; b < model.bodies.size(); ++b) poses[b] = body_pose(model.bodies[b], state.time);
}

// Time and step one step on, and the bodies' poses then.
void advance_clock(const Model& model, State& state) {
  ++state.step;
  state.time = static_cast<double>(state.step) * model.time_step;
  update_poses(model, state);
}

// The list, rebuilt when `moved` (the largest displacement since its build)
// asks for it, and the walls' cull budgets, which are measured at each build.
// `forces_follow`: called within a step, whose forces come next at these positions.
void keep_neighbors(const Model& model, State& state, double moved, bool forces_follow) {
  PhaseTimer t{state.work.timers, kPhaseNeighbor};
  StepWorkspace& w = state.work;
  const RebuildOutcome rebuilt = maintain_neighbors(state.particles, w.grid, state.neighbors, w.spring_carry,
                                                    model.neighbor.skin, model.neighbor.resort_every,
                                                    state.rebuilds, moved, forces_follow, w.springs_carried);
  if (!rebuilt.rebuilt) return;
  w.springs_carried = false;
  state.particles.compact_wall_sets();
  if (model.neighbor.wall_cull) measure_cull_budget(model, state);
}

// The guards, after the diagnostics are summed: throws StepFault when one trips.
void checks(const Model& model, State& state) {
  PhaseTimer t{state.work.timers, kPhaseChecks};
  gather_diagnostics(model, state);
  check_guards(model, state);
}

}  // namespace

void advance(const Model& model, State& state, std::uint64_t steps) {
  if (steps == 0) return;
  if (!state.work.initialized) initialize(model, state);
  double moved = timed(state, kPhaseIntegrate, [&] { return kick_and_drift(model, state); });
  for (std::uint64_t s = 1;; ++s) {
    advance_clock(model, state);
    keep_neighbors(model, state, moved, true);
    compute_forces(model, state);
    const bool overlap_trips = note_overlaps(model, state);
    if (s < steps && !overlap_trips) {
      // Between two steps of the call the closing kick and the next step's
      // opening kick and drift are one pass over the particles; the guards
      // need a look only when it found trouble, and the diagnostics are
      // gathered at the last step, for whoever reads them.
      if (timed(state, kPhaseIntegrate, [&] { return kick_scan_and_drift(model, state, moved); })) continue;
      checks(model, state);
      throw std::logic_error("kick_scan_and_drift found trouble that the guards do not");
    }
    timed(state, kPhaseIntegrate, [&] { kick_and_scan(model, state); });
    checks(model, state);
    if (s < steps) throw std::logic_error("note_overlaps and check_guards disagree");
    return;
  }
}

void step(const Model& model, State& state) { advance(model, state, 1); }

double open_step(const Model& model, State& state) {
  if (!state.work.initialized) initialize(model, state);
  return timed(state, kPhaseIntegrate, [&] { return kick_and_drift(model, state); });
}

void close_step(const Model& model, State& state, double moved) {
  step_forces(model, state, moved);
  finish_step(model, state);
}

void step_forces(const Model& model, State& state, double moved) {
  advance_clock(model, state);
  keep_neighbors(model, state, moved, true);
  compute_forces(model, state);
}

void finish_step(const Model& model, State& state, double whole_deepest) {
  note_overlaps(model, state, whole_deepest);
  timed(state, kPhaseIntegrate, [&] { kick_and_scan(model, state); });
  checks(model, state);
}

void compute_forces(const Model& model, State& state) {
  timed(state, kPhasePairForces, [&] { pair_forces(model, state); });
  timed(state, kPhaseWallForces, [&] { wall_forces(model, state); });
}

void rebuild_neighbors(const Model& model, State& state) { keep_neighbors(model, state, INFINITY, false); }

namespace {
// What initialize and resume share: checks of the model against the state,
// and the workspace sized and derived from them.
// `resuming`: the state's histories must be kept as they are (a checkpoint's);
// otherwise a list of another history width (a state run under another law)
// starts afresh, its springs dropped, as a change of law drops them.
void prepare(const Model& model, State& state, bool resuming) {
  const std::size_t n = state.particles.size();
  StepWorkspace& w = state.work;
  if (model.materials.count() == 0) throw std::invalid_argument("no material");
  if (model.wall_law.size() != model.bodies.size() * model.materials.count())
    throw std::invalid_argument("contact laws not built (Model::build_contact_laws)");
  w.nominal_masses = true;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned type = state.particles.type[i];
    if (type >= model.materials.count()) throw std::invalid_argument("particle type out of range");
    w.nominal_masses = w.nominal_masses && state.particles.inv_mass[i] == 1.0 / model.materials.materials[type].mass();
  }
  w.block_diagnostics.assign(reduce_block_count(n), BlockDiagnostics{});
  w.block_loads.assign(reduce_block_count(n) * model.bodies.size(), BodyLoad{});
  double max_radius = 0;
  w.uniform_radius = n > 0 ? state.particles.radius[0] : 0;
  for (double r : state.particles.radius) {
    max_radius = std::max(max_radius, r);
    if (r != w.uniform_radius) w.uniform_radius = 0;
  }
  // The history the law needs: with EPSD a rolling spring beside each
  // tangential one, in the list and in the wall slots.
  const bool epsd = model.materials.rolling == RollingModel::epsd;
  const unsigned width = epsd ? kRollingHistory : kTangentialHistory;
  NeighborList& list = state.neighbors;
  if (list.history_width != width && !list.slice_start.empty()) {
    if (resuming)
      throw std::invalid_argument(epsd ? "the contacts hold no rolling springs, and the case's EPSD rolling "
                                         "resistance needs them"
                                       : "the contacts hold rolling springs, and the case has no EPSD rolling "
                                         "resistance");
    list = NeighborList{};
  }
  list.history_width = width;
  state.particles.rolling_history = epsd;
  state.particles.wall_rolling.resize(epsd ? state.particles.wall_pool.size() : 0);
  w.deepest_since_look = w.deepest_of_run = OverlapRecord{};
  w.overlap_excursions = w.longest_overlap_excursion = 0;
  w.grid.configure(model.domain_min, model.domain_max, 2 * max_radius + model.neighbor.skin);
  update_poses(model, state);
  prepare_wall_culling(model, state);
}
}  // namespace

void initialize(const Model& model, State& state) {
  prepare(model, state, false);
  rebuild_neighbors(model, state);
  compute_forces(model, state);
  scan_velocities(state);
  gather_diagnostics(model, state);
  state.work.initialized = true;
}

void adopt(const Model& model, State& state, bool springs_in_carry) {
  prepare(model, state, true);
  state.work.springs_carried = springs_in_carry;
  if (state.loads.size() != model.bodies.size()) state.loads.assign(model.bodies.size(), BodyLoad{});
  state.neighbors.built_at.clear();  // the next close_step rebuilds
  state.work.initialized = true;
}

void resume(const Model& model, State& state) {
  prepare(model, state, true);
  if (model.neighbor.wall_cull) measure_cull_budget(model, state);
  if (state.loads.size() != model.bodies.size())
    throw std::invalid_argument("the checkpoint has " + std::to_string(state.loads.size()) + " bodies, the case " +
                                std::to_string(model.bodies.size()));
  if (std::fabs(state.time - static_cast<double>(state.step) * model.time_step) > 1e-9 * (1 + state.time))
    throw std::invalid_argument("the checkpoint's time does not match the case's time step");
  state.work.initialized = true;
}

double kinetic_energy(const State& state) {
  const ParticleStore& p = state.particles;
  return deterministic_sum<double>(p.owned(), [&](std::size_t i) {  // a rank's own beads
    return 0.5 * (norm2(p.velocity[i]) / p.inv_mass[i] + norm2(p.angular_velocity[i]) / p.inv_inertia[i]);
  });
}

}  // namespace blendem
