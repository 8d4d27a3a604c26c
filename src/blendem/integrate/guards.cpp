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

std::string describe_partner(const Model& model, const State& state) {
  const StepDiagnostics& d = state.diagnostics;
  if (!d.max_overlap_with_wall) return "particle id " + std::to_string(state.particles.id[d.max_overlap_partner]);
  for (const Body& b : model.bodies)
    if (d.max_overlap_partner >= b.first_shape && d.max_overlap_partner < b.first_shape + b.shape_count)
      return "wall '" + b.name + "' (its shape " + std::to_string(d.max_overlap_partner - b.first_shape) + ")";
  return "a wall";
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
  if (d.max_overlap_fraction > model.guards.max_overlap_fraction) {
    std::ostringstream out;
    out << "overlap of " << 100 * d.max_overlap_fraction << "% of the diameter, above the limit of "
        << 100 * model.guards.max_overlap_fraction
        << "% (guards.max_overlap): " << describe_particle(state, d.max_overlap_particle) << ", in contact with "
        << describe_partner(model, state) << "; the time step may be too large or a wall moves too fast";
    throw StepFault(out.str());
  }
}

bool overlap_guard_trips(const Model& model, const State& state) {
  double deepest = 0;
  for (const BlockDiagnostics& b : state.work.block_diagnostics) deepest = std::max(deepest, b.max_overlap_fraction);
  return deepest > model.guards.max_overlap_fraction;
}

}  // namespace blendem
