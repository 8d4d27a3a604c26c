#include "blendem/integrate/wall_phase.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "blendem/integrate/phase_support.hpp"
#include "blendem/integrate/wall_cull.hpp"

namespace blendem {
namespace {

// Gives a set of wall slots (all free) to each bead that this step tests
// against some body and has none: counted block by block, then handed out in
// bead order, so that the pool is laid out alike on any thread count.
void provide_wall_sets(const Model& model, State& state, const double* turned, bool cull) {
  ParticleStore& p = state.particles;
  const std::size_t n = p.size(), owned = p.owned(), bodies = model.bodies.size();
  if (bodies == 0) return;
  auto needs = [&](std::size_t i) {
    if (p.wall_set[i] != kNoWallSet) return false;
    for (std::size_t k = 0; k < bodies; ++k)
      if (!culled(state, turned, cull, i, k, bodies)) return true;
    return false;
  };
  std::vector<std::uint32_t>& first = state.work.block_new_sets;
  const std::size_t blocks = reduce_block_count(n);
  first.assign(blocks + 1, 0);
  // A block whose beads without slots are all out of reach (most, most steps)
  // is not scanned: its floor says so. A scanned block's floor is taken
  // afresh over the beads that stay without slots.
  const bool floors = cull && state.work.block_cull_floor.size() == blocks * bodies;
  auto settled = [&](std::size_t b) {
    for (std::size_t k = 0; floors && k < bodies; ++k)
      if (!(turned[k] < state.work.block_cull_floor[b * bodies + k])) return false;
    return floors;
  };
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    std::uint32_t count = 0;
    if (!settled(b)) {
      float* floor = floors ? state.work.block_cull_floor.data() + b * bodies : nullptr;
      for (std::size_t k = 0; floor && k < bodies; ++k) floor[k] = INFINITY;
      for (std::size_t i = b * kReduceBlock; i < std::min(owned, (b + 1) * kReduceBlock); ++i) {
        if (needs(i)) {
          ++count;
        } else if (floor && p.wall_set[i] == kNoWallSet) {
          for (std::size_t k = 0; k < bodies; ++k) floor[k] = std::min(floor[k], state.work.cull_budget[i * bodies + k]);
        }
      }
    }
    first[b + 1] = count;
  }
  for (std::size_t b = 0; b < blocks; ++b) first[b + 1] += first[b];
  if (first[blocks] == 0) return;
  const std::size_t old_size = p.wall_pool.size();
  p.grow_wall_pool(old_size + first[blocks]);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    if (first[b + 1] == first[b]) continue;  // most blocks, most steps
    std::uint32_t next = static_cast<std::uint32_t>(old_size + first[b]);
    for (std::size_t i = b * kReduceBlock; i < std::min(owned, (b + 1) * kReduceBlock); ++i)
      if (needs(i)) p.wall_set[i] = next++;
  }
}

// Bead i's wall terms into its force and torque and its block's diagnostics.
inline void add_wall_terms(ParticleStore& p, BlockDiagnostics& diag, std::size_t i, const WallTerms& t) {
  // No contact leaves t at +0, and the pair phase's sums are never −0
  // (a sum that starts at +0 cannot become −0): adding would change no
  // bit, so most beads' force and torque are not written again.
  if (t.contacts == 0) return;
  p.force[i] += t.force;
  p.torque[i] += t.torque;
  diag.wall_contacts += t.contacts;
  diag.lost_wall_histories += t.lost_histories;
  if (t.max_overlap_fraction > diag.max_overlap_fraction) {
    diag.max_overlap_fraction = t.max_overlap_fraction;
    diag.max_overlap_particle = static_cast<std::uint32_t>(i);
    diag.max_overlap_partner = t.max_overlap_shape;
    diag.max_overlap_with_wall = true;
  }
}

}  // namespace

void wall_forces(const Model& model, State& state) {
  ParticleStore& p = state.particles;
  const std::size_t n = p.size();
  const std::size_t bodies = model.bodies.size();
  const double dt = model.time_step;
  // Per body, its turn since the last build, against each bead's budget.
  double turned[64];
  const bool cull = model.neighbor.wall_cull && bodies <= 64 && state.work.cull_budget.size() == n * bodies;
  for (std::size_t k = 0; cull && k < bodies; ++k)
    turned[k] = std::fabs(model.bodies[k].motion.angle_at(state.time) - state.work.cull_angle[k]);
  provide_wall_sets(model, state, turned, cull);
  const ParticleView view = view_of(p);  // after the pool has grown
  static_assert(kReduceBlock % kCullTile == 0);
  const bool tiled = bodies > 0 && cull && state.work.tile_culled_last.size() == (n + kCullTile - 1) / kCullTile * bodies;
  const std::uint64_t every_body = bodies >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bodies) - 1;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    BlockDiagnostics& diag = state.work.block_diagnostics[b];
    BodyLoad* loads = state.work.block_loads.data() + b * bodies;
    for (std::size_t k = 0; k < bodies; ++k) loads[k] = BodyLoad{};
    // Ghosts meet the walls on the rank that owns them.
    const std::size_t end = std::min(p.owned(), (b + 1) * kReduceBlock);
    std::uint64_t culled_tests = 0;
    // Tile by tile: a tile whose beads are all out of reach of a body, and
    // were at the last evaluation (their slots freed then), is not visited
    // for that body (most of a bed's tiles, for every body).
    for (std::size_t first = b * kReduceBlock; first < end; first += kCullTile) {
      const std::size_t tile = first / kCullTile, last = std::min(end, first + kCullTile);
      std::uint64_t visit = ~std::uint64_t{0};  // bit k: the tile's beads are visited for body k (tiled)
      if (tiled) {
        for (std::size_t k = 0; k < bodies; ++k)
          if (state.work.tile_culled_last[tile * bodies + k] && turned[k] < state.work.tile_cull_floor[tile * bodies + k])
            visit &= ~(std::uint64_t{1} << k);
        const std::size_t skipped = bodies - static_cast<std::size_t>(std::popcount(visit & every_body));
        culled_tests += (last - first) * skipped;
        if (skipped == bodies) continue;
      }
      std::uint64_t all_culled = visit;  // bit k: every bead of the tile culled from body k (tiled)
      for (std::size_t i = first; i < last; ++i) {
        WallTerms t;
        for (std::size_t k = 0; k < bodies; ++k) {
          if (tiled && !(visit >> k & 1)) continue;
          const Body& body = model.bodies[k];
          if (culled(state, turned, cull, i, k, bodies)) {
            // Out of reach: exactly what sampling would find (no contact, no
            // history). Its slots are freed once; the flag is written only then.
            ++culled_tests;
            std::uint8_t& was_culled = state.work.culled_last[i * bodies + k];
            if (was_culled) continue;
            for (unsigned s = body.first_shape;
                 p.wall_set[i] != kNoWallSet && s < body.first_shape + body.shape_count; ++s)
              release_wall_slot(p.wall_pool[p.wall_set[i]], static_cast<std::int16_t>(s));
            was_culled = 1;
            continue;
          }
          if (tiled) all_culled &= ~(std::uint64_t{1} << k);
          if (cull) state.work.culled_last[i * bodies + k] = 0;
          wall_forces_of(static_cast<std::uint32_t>(i), view, model.shapes.data(), model.grids.data(),
                         body.first_shape, body.shape_count, state.work.poses[k], body.motion.enabled,
                         model.wall(k, p.type[i]), state.work.nominal_masses, dt, t, loads[k]);
        }
        add_wall_terms(p, diag, i, t);
      }
      if (tiled)
        for (std::size_t k = 0; k < bodies; ++k)
          if (visit >> k & 1) state.work.tile_culled_last[tile * bodies + k] = all_culled >> k & 1;
    }
    diag.culled_wall_tests += culled_tests;
  }
}

}  // namespace blendem
