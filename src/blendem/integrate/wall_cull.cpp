#include "blendem/integrate/wall_cull.hpp"

#include <algorithm>
#include <cmath>

#include "blendem/core/reduce.hpp"
#include "blendem/neighbor/rebuild_and_resort.hpp"

namespace blendem {
namespace {

// Lipschitz bound of the sampled fields: 1 for the analytic shapes, √3 for the
// trilinear interpolant of a distance field's nodes.
constexpr double kFieldLipschitz = 1.7320508075688772;

// The margin a bead's clearance from body k must exceed at the list's build to
// be out of reach now, the body unturned: it has moved at most
// kRebuildDisplacementFraction of the skin since (the rebuild rule of
// maintain_neighbors), and the field is √3-Lipschitz (plus the grids' slack).
double cull_margin(const Model& model, const State& state, std::size_t k) {
  return kFieldLipschitz * kRebuildDisplacementFraction * model.neighbor.skin + state.work.cull_slack[k] + 1e-9;
}

}  // namespace

// In the body's frame a bead moves by at most skin/2 + Δθ·ρ (ρ its distance
// from the axis now), which brings it at most √3 times closer to the body; so
// the budget is (clearance − margin) / (√3·ρ): +∞ for a body that does not
// turn, −1 for a bead within reach already.
void measure_cull_budget(const Model& model, State& state) {
  const ParticleStore& p = state.particles;
  const std::size_t n = p.size(), bodies = model.bodies.size();
  state.work.cull_budget.resize(n * bodies);
  state.work.culled_last.assign(n * bodies, 0);
  state.work.cull_angle.resize(bodies);
  for (std::size_t k = 0; k < bodies; ++k) state.work.cull_angle[k] = model.bodies[k].motion.angle_at(state.time);
  const std::vector<Vec3>& built = state.neighbors.built_at.size() == n ? state.neighbors.built_at : p.position;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    for (std::size_t k = 0; k < bodies; ++k) {
      const Body& body = model.bodies[k];
      const BodyPose& pose = state.work.poses[k];
      const Vec3 r = built[i];
      const Vec3 r_body = to_body_frame(pose, body.motion.enabled, r);
      const double phi =
          least_distance(model.shapes.data(), model.grids.data(), body.first_shape, body.shape_count, r_body);
      const double spare = phi - p.radius[i] - cull_margin(model, state, k);
      double budget = INFINITY;
      if (!(spare > 0)) {
        budget = -1;
      } else if (body.motion.enabled) {
        const Vec3 d = r - body.motion.axis_point;
        const double rho = norm(d - dot(d, body.motion.axis) * body.motion.axis);
        if (rho > 0) budget = spare / (kFieldLipschitz * rho);
      }
      // Rounded down, so that the float never overstates it.
      state.work.cull_budget[i * bodies + k] = std::nextafter(static_cast<float>(budget), -INFINITY);
    }
  }
  // New budgets: every block is scanned for wall sets at the next step, which
  // takes its floor afresh (provide_wall_sets).
  state.work.block_cull_floor.assign(reduce_block_count(n) * bodies, -INFINITY);
  const std::size_t tiles = (n + kCullTile - 1) / kCullTile;
  state.work.tile_cull_floor.resize(tiles * bodies);
  state.work.tile_culled_last.assign(tiles * bodies, 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < static_cast<std::ptrdiff_t>(tiles); ++t)
    for (std::size_t k = 0; k < bodies; ++k) {
      float floor = INFINITY;
      for (std::size_t i = t * kCullTile; i < std::min(n, (t + 1) * kCullTile); ++i)
        floor = std::min(floor, state.work.cull_budget[i * bodies + k]);
      state.work.tile_cull_floor[t * bodies + k] = floor;
    }
}

void prepare_wall_culling(const Model& model, State& state) {
  const std::size_t bodies = model.bodies.size();
  state.work.cull_slack.assign(bodies, 0);
  for (std::size_t k = 0; k < bodies; ++k) {
    const Body& body = model.bodies[k];
    for (unsigned s = body.first_shape; s < body.first_shape + body.shape_count; ++s)
      if (model.shapes[s].kind == ShapeKind::grid)
        state.work.cull_slack[k] =
            std::max(state.work.cull_slack[k], kFieldLipschitz * model.grids[model.shapes[s].grid].spacing);
  }
}

}  // namespace blendem
