#include "blendem/integrate/guards.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace blendem {
namespace {

std::string describe_particle(const State& state, std::uint32_t i) {
  const ParticleStore& p = state.particles;
  std::ostringstream out;
  out.precision(6);
  out << "particle id " << p.id[i] << " at (" << p.position[i].x << ", " << p.position[i].y << ", " << p.position[i].z
      << ") m, velocity (" << p.velocity[i].x << ", " << p.velocity[i].y << ", " << p.velocity[i].z << ") m/s, step "
      << state.step << ", t = " << state.time << " s";
  return out.str();
}

}  // namespace

std::string describe_wall_shape(const Model& model, std::uint32_t shape) {
  static constexpr const char* kKinds[] = {"a half-space", "a cylinder (inside)", "a cylinder (outside)", "a capsule",
                                           "a rod", "a mesh grid"};
  static_assert(sizeof kKinds / sizeof kKinds[0] == static_cast<std::size_t>(ShapeKind::grid) + 1);
  for (const Body& b : model.bodies)
    if (shape >= b.first_shape && shape < b.first_shape + b.shape_count)
      return "wall '" + b.name + "' (its shape " + std::to_string(shape - b.first_shape) + ": " +
             kKinds[static_cast<std::size_t>(model.shapes[shape].kind)] + ")";
  return "a wall";
}

namespace {

std::string describe_partner(const Model& model, const State& state) {
  const StepDiagnostics& d = state.diagnostics;
  if (!d.max_overlap_with_wall) return "particle id " + std::to_string(state.particles.id[d.max_overlap_partner]);
  return describe_wall_shape(model, d.max_overlap_partner);
}

// Whether the deepest overlap has stayed beyond guards.max_overlap for longer
// than guards.overlap_hold (0: any step beyond it).
bool held_too_long(const Model& model, const State& state) {
  const double held = static_cast<double>(state.overlap_beyond_steps) * model.time_step;
  return state.overlap_beyond_steps > 0 && held > model.guards.overlap_hold * (1 + 1e-9);
}

}  // namespace

void gather_diagnostics(const Model& model, State& state) {
  StepDiagnostics d;
  std::uint64_t entries = 0;
  double max_speed2 = 0;
  for (const BlockDiagnostics& b : state.work.block_diagnostics) {
    entries += b.pair_entries_in_contact;
    d.wall_contacts += b.wall_contacts;
    d.lost_wall_histories += b.lost_wall_histories;
    d.culled_wall_tests += b.culled_wall_tests;
    if (b.max_overlap_fraction > d.max_overlap_fraction) {
      d.max_overlap_fraction = b.max_overlap_fraction;
      d.max_overlap_particle = b.max_overlap_particle;
      d.max_overlap_partner = b.max_overlap_partner;
      d.max_overlap_with_wall = b.max_overlap_with_wall;
    }
    if (b.max_speed2 > max_speed2) {
      max_speed2 = b.max_speed2;
      d.fastest_particle = b.fastest_particle;
    }
    if (b.found_nan && !d.found_nan) {
      d.found_nan = true;
      d.nan_particle = b.nan_particle;
    }
  }
  d.contacts = entries;  // each pair once
  d.max_speed = std::sqrt(max_speed2);
  state.diagnostics = d;
  const std::size_t bodies = model.bodies.size();
  state.loads.assign(bodies, BodyLoad{});
  for (std::size_t b = 0; b < state.work.block_diagnostics.size(); ++b)
    for (std::size_t k = 0; k < bodies; ++k) state.loads[k] += state.work.block_loads[b * bodies + k];
}

void check_guards(const Model& model, const State& state) {
  const StepDiagnostics& d = state.diagnostics;
  if (d.found_nan) throw StepFault("non-finite value: " + describe_particle(state, d.nan_particle));
  if (d.max_speed > model.guards.max_speed) {
    std::ostringstream out;
    out << "speed " << d.max_speed << " m/s above the limit " << model.guards.max_speed
        << " m/s (guards.max_speed): " << describe_particle(state, d.fastest_particle);
    throw StepFault(out.str());
  }
  const GuardSettings& g = model.guards;
  const bool hard = d.max_overlap_fraction > g.hard_overlap_fraction;
  // A rank's part trips the hold only where its own deepest contact is beyond
  // (in one process a count above zero means it is).
  if (hard || (d.max_overlap_fraction > g.max_overlap_fraction && held_too_long(model, state))) {
    std::ostringstream out;
    out << "overlap of " << 100 * d.max_overlap_fraction << "% of the diameter, ";
    if (hard)
      out << "above the hard limit of " << 100 * g.hard_overlap_fraction << "% (guards.hard_overlap)";
    else
      out << "and the deepest overlap beyond " << 100 * g.max_overlap_fraction << "% (guards.max_overlap) for "
          << state.overlap_beyond_steps << " steps in a row, longer than guards.overlap_hold = " << g.overlap_hold
          << " s";
    out << ": " << describe_particle(state, d.max_overlap_particle) << ", in contact with "
        << describe_partner(model, state) << "; the time step may be too large or a wall moves too fast";
    throw StepFault(out.str());
  }
}

namespace {
// The block of the step's deepest overlap (of equal blocks the first: the same on any thread count).
std::size_t deepest_block(const StepWorkspace& w) {
  std::size_t deepest = 0;
  for (std::size_t b = 1; b < w.block_diagnostics.size(); ++b)
    if (w.block_diagnostics[b].max_overlap_fraction > w.block_diagnostics[deepest].max_overlap_fraction) deepest = b;
  return deepest;
}
}  // namespace

double deepest_overlap(const State& state) {
  const StepWorkspace& w = state.work;
  return w.block_diagnostics.empty() ? 0 : w.block_diagnostics[deepest_block(w)].max_overlap_fraction;
}

bool note_overlaps(const Model& model, State& state, double whole_deepest) {
  StepWorkspace& w = state.work;
  const std::size_t deepest = deepest_block(w);
  const double fraction = w.block_diagnostics.empty() ? 0 : w.block_diagnostics[deepest].max_overlap_fraction;
  const double counted = whole_deepest >= 0 ? whole_deepest : fraction;
  state.overlap_beyond_steps = counted > model.guards.max_overlap_fraction ? state.overlap_beyond_steps + 1 : 0;
  if (state.overlap_beyond_steps == 1) ++w.overlap_excursions;
  w.longest_overlap_excursion = std::max(w.longest_overlap_excursion, state.overlap_beyond_steps);
  if (fraction > w.deepest_since_look.fraction) {
    const BlockDiagnostics& b = w.block_diagnostics[deepest];
    const ParticleStore& p = state.particles;
    OverlapRecord& r = w.deepest_since_look;
    r.fraction = fraction;
    r.step = state.step;
    r.time = state.time;
    r.particle_id = p.id[b.max_overlap_particle];
    r.position = p.position[b.max_overlap_particle];
    r.radius = p.radius[b.max_overlap_particle];
    r.with_wall = b.max_overlap_with_wall;
    r.partner_id = r.with_wall ? b.max_overlap_partner : p.id[b.max_overlap_partner];
    r.partner_position = r.with_wall ? Vec3{} : p.position[b.max_overlap_partner];
    r.partner_radius = r.with_wall ? 0 : p.radius[b.max_overlap_partner];
    if (fraction > w.deepest_of_run.fraction) w.deepest_of_run = r;
  }
  return fraction > model.guards.hard_overlap_fraction ||
         (fraction > model.guards.max_overlap_fraction && held_too_long(model, state));
}

}  // namespace blendem
