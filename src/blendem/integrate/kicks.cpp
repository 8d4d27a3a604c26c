#include "blendem/integrate/kicks.hpp"

#include <algorithm>
#include <cmath>

#include "blendem/integrate/phase_support.hpp"

namespace blendem {
namespace {

// What the kicks and the drift of one block read besides the particles.
struct KickTerms {
  double half, dt;
  Vec3 g;
  const Vec3* built;  // the positions at the list's build; null when there is no list for these particles
};

KickTerms kick_terms(const Model& model, const State& state) {
  const bool listed = state.neighbors.built_at.size() == state.particles.size();
  return {0.5 * model.time_step, model.time_step, model.gravity, listed ? state.neighbors.built_at.data() : nullptr};
}

// The opening half kick and the drift of block b: v += (dt/2)·a,
// ω += (dt/2)·α, x += dt·v. Returns the largest squared displacement since
// the list was built, measured while the positions are at hand.
double kick_and_drift_block(ParticleStore& p, const KickTerms& k, std::size_t b) {
  double worst2 = 0;
  const std::size_t end = std::min(p.owned(), (b + 1) * kReduceBlock);  // ghosts: their owners move them
  for (std::size_t i = b * kReduceBlock; i < end; ++i) {
    p.velocity[i] += k.half * (p.inv_mass[i] * p.force[i] + k.g);
    p.angular_velocity[i] += (k.half * p.inv_inertia[i]) * p.torque[i];
    p.position[i] += k.dt * p.velocity[i];
    if (k.built) worst2 = std::max(worst2, norm2(p.position[i] - k.built[i]));
  }
  return worst2;
}

// Records a non-finite value and the fastest particle of a block.
void note_motion(BlockDiagnostics& diag, std::uint32_t i, Vec3 x, Vec3 v, Vec3 w) {
  const double v2 = norm2(v);
  const double sum = v2 + norm2(x) + norm2(w);
  if (!std::isfinite(sum) && !diag.found_nan) {
    diag.found_nan = true;
    diag.nan_particle = i;
  }
  if (v2 > diag.max_speed2) {
    diag.max_speed2 = v2;
    diag.fastest_particle = i;
  }
}

// The closing half kick of block b with the scan for NaN and the fastest
// particle in the same pass.
void kick_and_scan_block(ParticleStore& p, const KickTerms& k, std::size_t b, BlockDiagnostics& diag) {
  diag.max_speed2 = 0;
  diag.found_nan = false;
  const std::size_t end = std::min(p.owned(), (b + 1) * kReduceBlock);
  for (std::size_t i = b * kReduceBlock; i < end; ++i) {
    const Vec3 v = p.velocity[i] + k.half * (p.inv_mass[i] * p.force[i] + k.g);
    const Vec3 w = p.angular_velocity[i] + (k.half * p.inv_inertia[i]) * p.torque[i];
    p.velocity[i] = v;
    p.angular_velocity[i] = w;
    note_motion(diag, static_cast<std::uint32_t>(i), p.position[i], v, w);
  }
}

}  // namespace

double kick_and_drift(const Model& model, State& state) {
  ParticleStore& p = state.particles;
  const KickTerms k = kick_terms(model, state);
  const std::size_t n = p.size();
  double worst2 = 0;
#pragma omp parallel for schedule(static) reduction(max : worst2)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b)
    worst2 = std::max(worst2, kick_and_drift_block(p, k, b));
  return k.built ? std::sqrt(worst2) : INFINITY;
}

void kick_and_scan(const Model& model, State& state) {
  const KickTerms k = kick_terms(model, state);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(state.particles.size()); ++b)
    kick_and_scan_block(state.particles, k, b, state.work.block_diagnostics[b]);
}

bool kick_scan_and_drift(const Model& model, State& state, double& moved) {
  ParticleStore& p = state.particles;
  const KickTerms k = kick_terms(model, state);
  const std::size_t n = p.size();
  const double limit = model.guards.max_speed;
  double worst2 = 0;
  int trouble = 0;
#pragma omp parallel for schedule(static) reduction(max : worst2) reduction(| : trouble)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    BlockDiagnostics& diag = state.work.block_diagnostics[b];
    kick_and_scan_block(p, k, b, diag);
    // check_guards' tests of this block's part (the square root is monotonic).
    if (diag.found_nan || std::sqrt(diag.max_speed2) > limit) {
      trouble = 1;
      continue;
    }
    worst2 = std::max(worst2, kick_and_drift_block(p, k, b));
  }
  moved = k.built ? std::sqrt(worst2) : INFINITY;
  return trouble == 0;
}

void scan_velocities(State& state) {
  const ParticleStore& p = state.particles;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    BlockDiagnostics& diag = state.work.block_diagnostics[b];
    diag.max_speed2 = 0;
    diag.found_nan = false;
    const std::size_t end = std::min(p.owned(), (b + 1) * kReduceBlock);
    for (std::size_t i = b * kReduceBlock; i < end; ++i) {
      note_motion(diag, static_cast<std::uint32_t>(i), p.position[i], p.velocity[i], p.angular_velocity[i]);
    }
  }
}

}  // namespace blendem
