#include "blendem/integrate/step.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "blendem/core/prefetch.hpp"
#include "blendem/core/reduce.hpp"
#include "blendem/integrate/force_kernels.hpp"
#include "blendem/integrate/pair_slice.hpp"
#include "blendem/neighbor/rebuild_policy.hpp"

namespace blendem {
namespace {

using Clock = std::chrono::steady_clock;

struct PhaseTimer {
  PhaseTimers& timers;
  Phase phase;
  Clock::time_point start = Clock::now();
  ~PhaseTimer() { timers.seconds[phase] += std::chrono::duration<double>(Clock::now() - start).count(); }
};

ParticleView view_of(ParticleStore& p) {
  return {p.type.data(),     p.radius.data(),   p.inv_mass.data(),
          p.position.data(), p.velocity.data(), p.angular_velocity.data(),
          p.force.data(),    p.torque.data(),   p.wall_set.data(),
          p.wall_pool.data()};
}

std::ptrdiff_t blocks_of(std::size_t n) { return static_cast<std::ptrdiff_t>(reduce_block_count(n)); }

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
  const std::size_t end = std::min(p.size(), (b + 1) * kReduceBlock);
  for (std::size_t i = b * kReduceBlock; i < end; ++i) {
    p.velocity[i] += k.half * (p.inv_mass[i] * p.force[i] + k.g);
    p.angular_velocity[i] += (k.half * p.inv_inertia[i]) * p.torque[i];
    p.position[i] += k.dt * p.velocity[i];
    if (k.built) worst2 = std::max(worst2, norm2(p.position[i] - k.built[i]));
  }
  return worst2;
}

// The opening half kick and the drift of all particles. Returns the largest
// displacement since the list was built (INFINITY when there is no list for
// these particles).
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

void update_poses(const Model& model, State& state) {
  state.poses.resize(model.bodies.size());
  for (std::size_t b = 0; b < model.bodies.size(); ++b) state.poses[b] = body_pose(model.bodies[b], state.time);
}

// How far from the earliest unclaimed run pair_forces' threads look for one
// of their own share of the blocks (2, 3, 4, 6, 8, 16, 64 tried on the
// 100 000 bed: 4 to 8 best, session 18).
constexpr std::size_t kClaimWindow = 4;

// The thread that an OpenMP static loop over `blocks` iterations on
// `threads` threads gives iteration b (libgomp's split: the first
// blocks % threads threads take one more).
int static_share(std::size_t b, std::size_t blocks, int threads) {
  const std::size_t t = static_cast<std::size_t>(threads), chunk = blocks / t, extra = blocks % t;
  if (b < extra * (chunk + 1)) return static_cast<int>(b / (chunk + 1));
  return static_cast<int>(extra + (b - extra * (chunk + 1)) / chunk);
}

// Keeps the deepest contact of the block; of equal ones, the lowest row's (the
// slices visit a block's rows out of order, the result must not depend on it).
void note_pair_terms(BlockDiagnostics& diag, std::uint32_t i, std::uint32_t contacts, double fraction,
                     std::uint32_t partner) {
  diag.pair_entries_in_contact += contacts;
  const bool deeper = fraction > diag.max_overlap_fraction;
  const bool tie = fraction == diag.max_overlap_fraction && fraction > 0 && i < diag.max_overlap_particle;
  if (deeper || tie) {
    diag.max_overlap_fraction = fraction;
    diag.max_overlap_particle = i;
    diag.max_overlap_partner = partner;
    diag.max_overlap_with_wall = false;
  }
}

// Blocks are whole windows of lanes, so that each slice is one block's.
static_assert(kReduceBlock % kLaneWindow == 0);

// How many slices ahead the partners' kinematics and forces are fetched:
// the kernel's loads of them are scattered, and the CPU's own prefetchers do
// not see them coming. With the fetches, the pair phase took 11-17% less on
// one and two threads (beds and mixer); one, two, three or five slices ahead
// were alike within 2%, and fetching only positions and velocities, or no
// forces and torques, gained less (BENCHMARKS.md, session 12).
constexpr std::size_t kPrefetchSlices = 2;

// The list's own lines for the loop below, this many slices further ahead:
// the CPU's prefetchers did not have them in time, and the loop stalled on
// them (perf). With these and the springs fetched, the pair phase took 7% less
// on one and two threads; eight slices ahead gave the same (BENCHMARKS.md,
// session 13).
constexpr std::size_t kListAhead = 4;

void prefetch_partners(const PairSliceIn& in, std::size_t s, std::size_t slices) {
  const ParticleView& p = in.particles;
  const std::uint32_t first = in.list.slice_start[s], end = in.list.slice_start[s + 1];
  if (s + kListAhead < slices)
    for (std::uint32_t e = in.list.slice_start[s + kListAhead]; e < in.list.slice_start[s + kListAhead + 1]; e += 16)
      prefetch(in.list.neighbors + e);
  // The slice's springs, which the kernel reads and writes, up to its live
  // width: past it the kernel reads them only for a new contact. The slice
  // may be another thread's, at it now (a stale width only misses a line).
  const std::uint32_t live_end =
      in.list.live_width
          ? std::min(end, first + std::atomic_ref(in.list.live_width[s]).load(std::memory_order_relaxed) * kSliceRows)
          : end;
  for (std::size_t e = 3 * std::size_t{first}; e < 3 * std::size_t{live_end}; e += 8)
    prefetch<true>(in.list.springs + e);
  // Past the touch width only the positions are read, while the pairs stay apart.
  const std::uint32_t touching_end =
      in.list.touch_width ? std::min(end, first + in.list.touch_width[s] * kSliceRows) : end;
  for (std::uint32_t e = first; e < touching_end; ++e) {
    const std::uint32_t j = in.list.neighbors[e];
    prefetch(&p.position[j]);
    prefetch(&p.velocity[j]);
    prefetch(&p.angular_velocity[j]);
    prefetch<true>(&p.force[j]);
    prefetch<true>(&p.torque[j]);
  }
  for (std::uint32_t e = touching_end; e < end; ++e) prefetch(&p.position[in.list.neighbors[e]]);
}

// The rows of block b, slice by slice (pair_slice.hpp): each row's own sums
// are added to its particle, whose force holds the reactions it took so far.
void pair_forces_of_block(const PairSliceIn& in, std::size_t slices, std::size_t b, bool vectorised,
                          BlockDiagnostics& diag) {
  alignas(64) SliceSums sums;
  const ParticleView& p = in.particles;
  constexpr std::size_t kBlockSlices = kReduceBlock / kSliceRows;
  for (std::size_t s = b * kBlockSlices; s < std::min(slices, (b + 1) * kBlockSlices); ++s) {
    if (s + kPrefetchSlices < slices) prefetch_partners(in, s + kPrefetchSlices, slices);
    if (vectorised)
      evaluate_pair_slice(in, static_cast<std::uint32_t>(s), sums);
    else
      evaluate_pair_slice_scalar(in, static_cast<std::uint32_t>(s), sums);
    for (std::size_t l = 0; l < kSliceRows; ++l) {
      const std::uint32_t r = in.list.lane_row[s * kSliceRows + l];
      if (r == kNoRow) continue;
      p.force[r] += Vec3{sums.fx[l], sums.fy[l], sums.fz[l]};
      p.torque[r] += Vec3{sums.tx[l], sums.ty[l], sums.tz[l]};
      note_pair_terms(diag, r, sums.contacts[l], sums.deepest[l], sums.partner[l]);
    }
  }
}

// Sets force and torque to the particle–particle forces (each particle block
// is zeroed by the first block that adds into it). The list holds each pair
// once, from the lower index, and orders the blocks in phases whose runs of
// consecutive blocks add into disjoint particles (plan_phases). The threads
// claim the runs in that order and take each run's blocks in turn, waiting
// only until the blocks each depends on (the previous writer of each particle
// block it adds into) are done; no deadlock, since runs are claimed in order:
// the earliest unfinished block's thread is at it (the blocks before it in its
// run are done) and all it waits for comes earlier. Every particle block takes
// its writers in phase order, so the order of the sums into each particle is
// fixed by the list alone, the same on any thread count.
void pair_forces(const Model& model, State& state) {
  ParticleStore& p = state.particles;
  PairSliceIn in;
  in.particles = view_of(p);
  in.list = state.neighbors.view();
  in.laws = model.materials.pair_law.data();
  in.type_count = static_cast<unsigned>(model.materials.count());
  in.particle_damping_mass = model.materials.damping_mass == DampingMass::particle;
  in.nominal_masses = state.nominal_masses;
  in.uniform_radius = state.uniform_radius;
  in.clamp_normal = model.materials.clamp_normal;
  in.dt = model.time_step;
  const bool vectorised = load_slice_laws(in) && pair_slice_vectorised();
  const NeighborList& list = state.neighbors;
  const std::size_t slices = list.slice_count();
  const std::size_t runs = list.run_start.empty() ? 0 : list.run_start.size() - 1;
  // Done flags by evaluation number: no pass to clear them.
  if (state.pair_block_done.size() != state.block_diagnostics.size() || ++state.pair_evaluations == 0)
    state.pair_block_done.assign(state.block_diagnostics.size(), 0), state.pair_evaluations = 1;
  const std::uint32_t now = state.pair_evaluations;
  std::uint32_t* done = state.pair_block_done.data();
  // The threads claim the runs one by one near the front of the phase order:
  // the next run is most often of the same phase as those being evaluated,
  // so it seldom waits. (Each thread taking a fixed run of the blocks, as the
  // other phases' static loops share them out, kept the threads waiting three
  // to ten times longer: BENCHMARKS.md, session 12.) Of the kClaimWindow
  // earliest unclaimed runs, a thread takes the first that starts in its own
  // share of those static loops, or else the earliest: so most beads' numbers
  // are in the cache of the core that integrates them next (session 18: on a
  // Zen 5 guest the 100 000 bed's integration took longer on two threads
  // than on one without it). No deadlock: the earliest unclaimed run is in
  // every window, and the thread of its share, when free, takes it (it has
  // no earlier one of its own left), as does any thread with none of its own
  // in the window.
  const std::size_t blocks = state.block_diagnostics.size();
  if (state.run_claimed.size() != runs || now == 1) state.run_claimed.assign(runs, 0);
  std::uint32_t* claimed = state.run_claimed.data();
  std::atomic<std::size_t> lowest{0};
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    auto take = [&](std::size_t u) {
      std::uint32_t was = std::atomic_ref<std::uint32_t>(claimed[u]).load(std::memory_order_relaxed);
      return was != now &&
             std::atomic_ref<std::uint32_t>(claimed[u]).compare_exchange_strong(was, now, std::memory_order_relaxed);
    };
    for (;;) {
      std::size_t low = lowest.load(std::memory_order_relaxed);
      while (low < runs && std::atomic_ref<std::uint32_t>(claimed[low]).load(std::memory_order_relaxed) == now) ++low;
      if (low >= runs) break;
      std::size_t u = runs;
      for (std::size_t v = low; v < std::min(runs, low + kClaimWindow) && u == runs; ++v)
        if (static_share(list.phase_blocks[list.run_start[v]], blocks, team) == t && take(v)) u = v;
      for (std::size_t v = low; v < runs && u == runs; ++v)
        if (take(v)) u = v;
      if (u == runs) break;
      // Monotone: a stale lower value only costs the next scan a few steps.
      for (std::size_t seen = lowest.load(std::memory_order_relaxed);
           seen < low && !lowest.compare_exchange_weak(seen, low, std::memory_order_relaxed);) {
      }
      for (std::size_t k = list.run_start[u]; k < list.run_start[u + 1]; ++k) {
        for (std::uint32_t e = list.after_start[k]; e < list.after_start[k + 1]; ++e) {
          const std::atomic_ref<std::uint32_t> flag(done[list.after[e]]);
          for (unsigned spins = 0; flag.load(std::memory_order_acquire) != now; ++spins)
            if (spins > 64) std::this_thread::yield();
        }
        for (std::uint32_t e = list.firsts_start[k]; e < list.firsts_start[k + 1]; ++e) {
          const std::size_t first = list.firsts[e] * kReduceBlock, end = std::min(p.size(), first + kReduceBlock);
          for (std::size_t i = first; i < end; ++i) p.force[i] = p.torque[i] = Vec3{};
        }
        const std::uint32_t b = list.phase_blocks[k];
        BlockDiagnostics& diag = state.block_diagnostics[b];
        diag = BlockDiagnostics{};
        pair_forces_of_block(in, slices, b, vectorised, diag);
        std::atomic_ref<std::uint32_t>(done[b]).store(now, std::memory_order_release);
      }
    }
  }
}

// Lipschitz bound of the sampled fields: 1 for the analytic shapes, √3 for the
// trilinear interpolant of a distance field's nodes.
constexpr double kFieldLipschitz = 1.7320508075688772;

// The margin a bead's clearance from body k must exceed at the list's build to
// be out of reach now, the body unturned: it has moved less than skin/2 since
// (the rebuild rule), and the field is √3-Lipschitz (plus the grids' slack).
double cull_margin(const Model& model, const State& state, std::size_t k) {
  return kFieldLipschitz * 0.5 * model.neighbor.skin + state.cull_slack[k] + 1e-9;
}

// For each bead and body, at the positions and poses of now (a list build, or
// a resume): the turn of the body, in radians from its angle now, within
// which the bead stays out of its reach. In the body's frame a bead moves by
// at most skin/2 + Δθ·ρ (ρ its distance from the axis now), which brings it
// at most √3 times closer to the body; so the budget is
// (clearance − margin) / (√3·ρ): +∞ for a body that does not turn, −1 for a
// bead within reach already.
void measure_cull_budget(const Model& model, State& state) {
  const ParticleStore& p = state.particles;
  const std::size_t n = p.size(), bodies = model.bodies.size();
  state.cull_budget.resize(n * bodies);
  state.culled_last.assign(n * bodies, 0);
  state.cull_angle.resize(bodies);
  for (std::size_t k = 0; k < bodies; ++k) state.cull_angle[k] = model.bodies[k].motion.angle_at(state.time);
  const std::vector<Vec3>& built = state.neighbors.built_at.size() == n ? state.neighbors.built_at : p.position;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    for (std::size_t k = 0; k < bodies; ++k) {
      const Body& body = model.bodies[k];
      const BodyPose& pose = state.poses[k];
      const Vec3 r = built[i];
      const Vec3 r_body =
          body.motion.enabled ? transpose_times(pose.rotation, r - pose.axis_point) + pose.axis_point : r;
      double phi = 1e30;
      for (unsigned s = body.first_shape; s < body.first_shape + body.shape_count; ++s)
        phi = std::min(phi, sample_shape(model.shapes[s], model.grids.data(), r_body).distance);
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
      state.cull_budget[i * bodies + k] = std::nextafter(static_cast<float>(budget), -INFINITY);
    }
  }
  // New budgets: every block is scanned for wall sets at the next step, which
  // takes its floor afresh (provide_wall_sets).
  state.block_cull_floor.assign(reduce_block_count(n) * bodies, -INFINITY);
  const std::size_t tiles = (n + kCullTile - 1) / kCullTile;
  state.tile_cull_floor.resize(tiles * bodies);
  state.tile_culled_last.assign(tiles * bodies, 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t t = 0; t < static_cast<std::ptrdiff_t>(tiles); ++t)
    for (std::size_t k = 0; k < bodies; ++k) {
      float floor = INFINITY;
      for (std::size_t i = t * kCullTile; i < std::min(n, (t + 1) * kCullTile); ++i)
        floor = std::min(floor, state.cull_budget[i * bodies + k]);
      state.tile_cull_floor[t * bodies + k] = floor;
    }
}

void prepare_wall_culling(const Model& model, State& state) {
  const std::size_t bodies = model.bodies.size();
  state.cull_slack.assign(bodies, 0);
  for (std::size_t k = 0; k < bodies; ++k) {
    const Body& body = model.bodies[k];
    for (unsigned s = body.first_shape; s < body.first_shape + body.shape_count; ++s)
      if (model.shapes[s].kind == ShapeKind::grid)
        state.cull_slack[k] =
            std::max(state.cull_slack[k], kFieldLipschitz * model.grids[model.shapes[s].grid].spacing);
  }
}

// Whether bead i is out of reach of body k this step (wall culling).
inline bool culled(const State& state, const double* turned, bool cull, std::size_t i, std::size_t k,
                   std::size_t bodies) {
  return cull && turned[k] < state.cull_budget[i * bodies + k];
}

// Gives a set of wall slots (all free) to each bead that this step tests
// against some body and has none: counted block by block, then handed out in
// bead order, so that the pool is laid out alike on any thread count.
void provide_wall_sets(const Model& model, State& state, const double* turned, bool cull) {
  ParticleStore& p = state.particles;
  const std::size_t n = p.size(), bodies = model.bodies.size();
  if (bodies == 0) return;
  auto needs = [&](std::size_t i) {
    if (p.wall_set[i] != kNoWallSet) return false;
    for (std::size_t k = 0; k < bodies; ++k)
      if (!culled(state, turned, cull, i, k, bodies)) return true;
    return false;
  };
  std::vector<std::uint32_t>& first = state.block_new_sets;
  const std::size_t blocks = reduce_block_count(n);
  first.assign(blocks + 1, 0);
  // A block whose beads without slots are all out of reach (most, most steps)
  // is not scanned: its floor says so. A scanned block's floor is taken
  // afresh over the beads that stay without slots.
  const bool floors = cull && state.block_cull_floor.size() == blocks * bodies;
  auto settled = [&](std::size_t b) {
    for (std::size_t k = 0; floors && k < bodies; ++k)
      if (!(turned[k] < state.block_cull_floor[b * bodies + k])) return false;
    return floors;
  };
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    std::uint32_t count = 0;
    if (!settled(b)) {
      float* floor = floors ? state.block_cull_floor.data() + b * bodies : nullptr;
      for (std::size_t k = 0; floor && k < bodies; ++k) floor[k] = INFINITY;
      for (std::size_t i = b * kReduceBlock; i < std::min(n, (b + 1) * kReduceBlock); ++i) {
        if (needs(i)) {
          ++count;
        } else if (floor && p.wall_set[i] == kNoWallSet) {
          for (std::size_t k = 0; k < bodies; ++k) floor[k] = std::min(floor[k], state.cull_budget[i * bodies + k]);
        }
      }
    }
    first[b + 1] = count;
  }
  for (std::size_t b = 0; b < blocks; ++b) first[b + 1] += first[b];
  if (first[blocks] == 0) return;
  const std::size_t old_size = p.wall_pool.size();
  p.wall_pool.resize(old_size + first[blocks]);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    if (first[b + 1] == first[b]) continue;  // most blocks, most steps
    std::uint32_t next = static_cast<std::uint32_t>(old_size + first[b]);
    for (std::size_t i = b * kReduceBlock; i < std::min(n, (b + 1) * kReduceBlock); ++i)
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

void wall_forces(const Model& model, State& state) {
  ParticleStore& p = state.particles;
  const std::size_t n = p.size();
  const std::size_t bodies = model.bodies.size();
  const double dt = model.time_step;
  // Per body, its turn since the last build, against each bead's budget.
  double turned[64];
  const bool cull = model.neighbor.wall_cull && bodies <= 64 && state.cull_budget.size() == n * bodies;
  for (std::size_t k = 0; cull && k < bodies; ++k)
    turned[k] = std::fabs(model.bodies[k].motion.angle_at(state.time) - state.cull_angle[k]);
  provide_wall_sets(model, state, turned, cull);
  const ParticleView view = view_of(p);  // after the pool has grown
  static_assert(kReduceBlock % kCullTile == 0);
  const bool tiled = bodies > 0 && cull && state.tile_culled_last.size() == (n + kCullTile - 1) / kCullTile * bodies;
  const std::uint64_t every_body = bodies >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bodies) - 1;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    BlockDiagnostics& diag = state.block_diagnostics[b];
    BodyLoad* loads = state.block_loads.data() + b * bodies;
    for (std::size_t k = 0; k < bodies; ++k) loads[k] = BodyLoad{};
    const std::size_t end = std::min(n, (b + 1) * kReduceBlock);
    std::uint64_t culled_tests = 0;
    // Tile by tile: a tile whose beads are all out of reach of a body, and
    // were at the last evaluation (their slots freed then), is not visited
    // for that body (most of a bed's tiles, for every body).
    for (std::size_t first = b * kReduceBlock; first < end; first += kCullTile) {
      const std::size_t tile = first / kCullTile, last = std::min(end, first + kCullTile);
      std::uint64_t visit = ~std::uint64_t{0};  // bit k: the tile's beads are visited for body k (tiled)
      if (tiled) {
        for (std::size_t k = 0; k < bodies; ++k)
          if (state.tile_culled_last[tile * bodies + k] && turned[k] < state.tile_cull_floor[tile * bodies + k])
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
            std::uint8_t& was_culled = state.culled_last[i * bodies + k];
            if (was_culled) continue;
            for (unsigned s = body.first_shape;
                 p.wall_set[i] != kNoWallSet && s < body.first_shape + body.shape_count; ++s)
              release_wall_slot(p.wall_pool[p.wall_set[i]], static_cast<std::int16_t>(s));
            was_culled = 1;
            continue;
          }
          if (tiled) all_culled &= ~(std::uint64_t{1} << k);
          if (cull) state.culled_last[i * bodies + k] = 0;
          wall_forces_of(static_cast<std::uint32_t>(i), view, model.shapes.data(), model.grids.data(),
                         body.first_shape, body.shape_count, state.poses[k], body.motion.enabled,
                         model.wall(k, p.type[i]), state.nominal_masses, dt, t, loads[k]);
        }
        add_wall_terms(p, diag, i, t);
      }
      if (tiled)
        for (std::size_t k = 0; k < bodies; ++k)
          if (visit >> k & 1) state.tile_culled_last[tile * bodies + k] = all_culled >> k & 1;
    }
    diag.culled_wall_tests += culled_tests;
  }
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
  const std::size_t end = std::min(p.size(), (b + 1) * kReduceBlock);
  for (std::size_t i = b * kReduceBlock; i < end; ++i) {
    const Vec3 v = p.velocity[i] + k.half * (p.inv_mass[i] * p.force[i] + k.g);
    const Vec3 w = p.angular_velocity[i] + (k.half * p.inv_inertia[i]) * p.torque[i];
    p.velocity[i] = v;
    p.angular_velocity[i] = w;
    note_motion(diag, static_cast<std::uint32_t>(i), p.position[i], v, w);
  }
}

void kick_and_scan(const Model& model, State& state) {
  const KickTerms k = kick_terms(model, state);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(state.particles.size()); ++b)
    kick_and_scan_block(state.particles, k, b, state.block_diagnostics[b]);
}

// The closing half kick of one step and the opening half kick and drift of
// the next, block by block, so that each block's numbers pass through memory
// once for both (as two passes they moved twice: at 10⁶ beads the two passes
// ran at the machine's memory bandwidth). The same block kernels as
// kick_and_scan then kick_and_drift: the same bits. A block whose kick finds
// a NaN or a speed over the guard's limit is left at the end of its step, so
// that the guard's message describes that particle as step() would; the
// function then returns false and the caller checks the guards.
bool kick_scan_and_drift(const Model& model, State& state, double& moved) {
  ParticleStore& p = state.particles;
  const KickTerms k = kick_terms(model, state);
  const std::size_t n = p.size();
  const double limit = model.guards.max_speed;
  double worst2 = 0;
  int trouble = 0;
#pragma omp parallel for schedule(static) reduction(max : worst2) reduction(| : trouble)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    BlockDiagnostics& diag = state.block_diagnostics[b];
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

// Finds NaN and the fastest particle, block by block.
void scan_velocities(State& state) {
  const ParticleStore& p = state.particles;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks_of(n); ++b) {
    BlockDiagnostics& diag = state.block_diagnostics[b];
    diag.max_speed2 = 0;
    diag.found_nan = false;
    const std::size_t end = std::min(n, (b + 1) * kReduceBlock);
    for (std::size_t i = b * kReduceBlock; i < end; ++i) {
      note_motion(diag, static_cast<std::uint32_t>(i), p.position[i], p.velocity[i], p.angular_velocity[i]);
    }
  }
}

void gather_diagnostics(const Model& model, State& state) {
  StepDiagnostics d;
  std::uint64_t entries = 0;
  double max_speed2 = 0;
  for (const BlockDiagnostics& b : state.block_diagnostics) {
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
  for (std::size_t b = 0; b < state.block_diagnostics.size(); ++b)
    for (std::size_t k = 0; k < bodies; ++k) state.loads[k] += state.block_loads[b * bodies + k];
}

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

// Whether check_guards' overlap test would trip on the forces just evaluated
// (gather_diagnostics' maximum over the blocks, taken alone).
bool overlap_guard_trips(const Model& model, const State& state) {
  double deepest = 0;
  for (const BlockDiagnostics& b : state.block_diagnostics) deepest = std::max(deepest, b.max_overlap_fraction);
  return deepest > model.guards.max_overlap_fraction;
}

}  // namespace

void compute_forces(const Model& model, State& state) {
  {
    PhaseTimer t{state.timers, kPhasePairForces};
    pair_forces(model, state);
  }
  {
    PhaseTimer t{state.timers, kPhaseWallForces};
    wall_forces(model, state);
  }
}

namespace {
// What initialize and resume share: checks and scratch.
void prepare(const Model& model, State& state) {
  const std::size_t n = state.particles.size();
  if (model.materials.count() == 0) throw std::invalid_argument("no material");
  if (model.wall_law.size() != model.bodies.size() * model.materials.count())
    throw std::invalid_argument("contact laws not built (Model::build_contact_laws)");
  state.nominal_masses = true;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned type = state.particles.type[i];
    if (type >= model.materials.count()) throw std::invalid_argument("particle type out of range");
    state.nominal_masses =
        state.nominal_masses && state.particles.inv_mass[i] == 1.0 / model.materials.materials[type].mass();
  }
  state.block_diagnostics.assign(reduce_block_count(n), BlockDiagnostics{});
  state.block_loads.assign(reduce_block_count(n) * model.bodies.size(), BodyLoad{});
  double max_radius = 0;
  state.uniform_radius = n > 0 ? state.particles.radius[0] : 0;
  for (double r : state.particles.radius) {
    max_radius = std::max(max_radius, r);
    if (r != state.uniform_radius) state.uniform_radius = 0;
  }
  state.grid.configure(model.domain_min, model.domain_max, 2 * max_radius + model.neighbor.skin);
  update_poses(model, state);
  prepare_wall_culling(model, state);
}
}  // namespace

void resume(const Model& model, State& state) {
  prepare(model, state);
  if (model.neighbor.wall_cull) measure_cull_budget(model, state);
  if (state.loads.size() != model.bodies.size())
    throw std::invalid_argument("the checkpoint has " + std::to_string(state.loads.size()) + " bodies, the case " +
                                std::to_string(model.bodies.size()));
  if (std::fabs(state.time - static_cast<double>(state.step) * model.time_step) > 1e-9 * (1 + state.time))
    throw std::invalid_argument("the checkpoint's time does not match the case's time step");
  state.initialized = true;
}

// The list, rebuilt when `moved` (the largest displacement since its build)
// asks for it, and the walls' cull budgets, which are measured at each build.
// `forces_follow`: called within a step, whose forces come next at these positions.
void keep_neighbors(const Model& model, State& state, double moved, bool forces_follow) {
  PhaseTimer t{state.timers, kPhaseNeighbor};
  const RebuildOutcome rebuilt =
      maintain_neighbors(state.particles, state.grid, state.neighbors, state.spring_carry, model.neighbor.skin,
                         model.neighbor.resort_every, state.rebuilds, moved, forces_follow);
  if (!rebuilt.rebuilt) return;
  state.particles.compact_wall_sets();
  if (model.neighbor.wall_cull) measure_cull_budget(model, state);
}

void rebuild_neighbors(const Model& model, State& state) { keep_neighbors(model, state, INFINITY, false); }

void initialize(const Model& model, State& state) {
  prepare(model, state);
  rebuild_neighbors(model, state);
  compute_forces(model, state);
  scan_velocities(state);
  gather_diagnostics(model, state);
  state.initialized = true;
}

void advance(const Model& model, State& state, std::uint64_t steps) {
  if (steps == 0) return;
  if (!state.initialized) initialize(model, state);
  double moved;
  {
    PhaseTimer t{state.timers, kPhaseIntegrate};
    moved = kick_and_drift(model, state);
  }
  for (std::uint64_t s = 1;; ++s) {
    ++state.step;
    state.time = static_cast<double>(state.step) * model.time_step;
    update_poses(model, state);
    keep_neighbors(model, state, moved, true);
    compute_forces(model, state);
    // Between two steps of the call: both half kicks and the drift in one
    // pass. The guards then need no check unless the pass found trouble (the
    // overlap guard, which the forces settle, is checked first); the
    // diagnostics are gathered at the call's last step, for whoever reads them.
    if (s < steps && !overlap_guard_trips(model, state)) {
      bool clean;
      {
        PhaseTimer t{state.timers, kPhaseIntegrate};
        clean = kick_scan_and_drift(model, state, moved);
      }
      if (clean) continue;
      PhaseTimer t{state.timers, kPhaseChecks};
      gather_diagnostics(model, state);
      check_guards(model, state);
      throw std::logic_error("kick_scan_and_drift found trouble that the guards do not");
    }
    {
      PhaseTimer t{state.timers, kPhaseIntegrate};
      kick_and_scan(model, state);
    }
    {
      PhaseTimer t{state.timers, kPhaseChecks};
      gather_diagnostics(model, state);
      check_guards(model, state);
    }
    if (s < steps) throw std::logic_error("overlap_guard_trips and check_guards disagree");
    return;
  }
}

void step(const Model& model, State& state) { advance(model, state, 1); }

double kinetic_energy(const State& state) {
  const ParticleStore& p = state.particles;
  return deterministic_sum<double>(p.size(), [&](std::size_t i) {
    return 0.5 * (norm2(p.velocity[i]) / p.inv_mass[i] + norm2(p.angular_velocity[i]) / p.inv_inertia[i]);
  });
}

}  // namespace blendem
