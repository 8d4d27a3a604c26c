#include "blendem/integrate/pair_phase.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>

#include "blendem/core/prefetch.hpp"
#include "blendem/integrate/pair_slice.hpp"
#include "blendem/integrate/phase_support.hpp"

namespace blendem {
namespace {

// About 1 ms of spinning (a pause takes 18 ns on the Zen 5 guest): 2000
// spins (37 µs) and then sleeps cost the 100 000 bed 3% of its rate alone,
// 50 000 nothing; beside two busy loops both are as fast (a determinism
// test: 4.4 and 4.7 s, and 224 s when waits yielded).
constexpr unsigned kSpinsBeforeSleep = 50'000;

inline void spin_pause() {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_ia32_pause();
#endif
}

// How far from the earliest unclaimed run pair_forces' threads look for one
// of their own share of the blocks (2, 3, 4, 6, 8, 16, 64 tried on the
// 100 000 bed: 4 to 8 best, docs/bench-log/2026-12-18.md).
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
// forces and torques, gained less (docs/bench-log/2026-12-17.md).
constexpr std::size_t kPrefetchSlices = 2;

// The list's own lines for the loop below, this many slices further ahead:
// the CPU's prefetchers did not have them in time, and the loop stalled on
// them (perf). With these and the springs fetched, the pair phase took 7% less
// on one and two threads; eight slices ahead gave the same
// (docs/bench-log/2026-12-17.md).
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
  const std::size_t w = in.list.history_width;
  for (std::size_t e = w * first; e < w * live_end; e += 8)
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

}  // namespace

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
  in.nominal_masses = state.work.nominal_masses;
  in.uniform_radius = state.work.uniform_radius;
  in.clamp_normal = model.materials.clamp_normal;
  in.hertz_mindlin = model.materials.contact_model == ContactModel::hertz_mindlin;
  in.rolling = model.materials.rolling;
  in.cohesion = model.materials.cohesion == CohesionModel::sjkr;
  in.dt = model.time_step;
  // LIGGGHTS's tangential choices are the scalar kernel's alone (a comparison's option).
  const bool vectorised = load_slice_laws(in) && pair_slice_vectorised() && !model.materials.liggghts_tangential;
  const NeighborList& list = state.neighbors;
  const std::size_t slices = list.slice_count();
  const std::size_t runs = list.run_start.empty() ? 0 : list.run_start.size() - 1;
  // Done flags by evaluation number: no pass to clear them.
  if (state.work.pair_block_done.size() != state.work.block_diagnostics.size() || ++state.work.pair_evaluations == 0)
    state.work.pair_block_done.assign(state.work.block_diagnostics.size(), 0), state.work.pair_evaluations = 1;
  const std::uint32_t now = state.work.pair_evaluations;
  std::uint32_t* done = state.work.pair_block_done.data();
  const std::atomic_ref<std::uint32_t> sleepers(state.work.pair_sleepers);
  // The threads claim the runs one by one near the front of the phase order:
  // the next run is most often of the same phase as those being evaluated,
  // so it seldom waits. (Each thread taking a fixed run of the blocks, as the
  // other phases' static loops share them out, kept the threads waiting three
  // to ten times longer: docs/bench-log/2026-12-17.md.) Of the kClaimWindow
  // earliest unclaimed runs, a thread takes the first that starts in its own
  // share of those static loops, or else the earliest: so most beads' numbers
  // are in the cache of the core that integrates them next (docs/bench-log/2026-12-18.md: on a
  // Zen 5 guest the 100 000 bed's integration took longer on two threads
  // than on one without it). No deadlock: the earliest unclaimed run is in
  // every window, and the thread of its share, when free, takes it (it has
  // no earlier one of its own left), as does any thread with none of its own
  // in the window.
  const std::size_t blocks = state.work.block_diagnostics.size();
  if (state.work.run_claimed.size() != runs || now == 1) state.work.run_claimed.assign(runs, 0);
  std::uint32_t* claimed = state.work.run_claimed.data();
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
          // A spin of some microseconds (most waits end within it), then
          // asleep until the block's thread says it is done: a thread that
          // yielded instead gave its core to whatever else ran there for a
          // whole time slice, and on a busy machine every step took milliseconds.
          for (unsigned spins = 0;; ++spins) {
            const std::uint32_t seen = flag.load(std::memory_order_acquire);
            if (seen == now) break;
            if (spins < kSpinsBeforeSleep) {
              spin_pause();
              continue;
            }
            // Counted before the flag is looked at again (wait() sleeps only
            // while it still reads `seen`), so that the finishing thread,
            // which stores its flag before it reads the count, sees it.
            sleepers.fetch_add(1, std::memory_order_seq_cst);
            flag.wait(seen, std::memory_order_seq_cst);
            sleepers.fetch_sub(1, std::memory_order_relaxed);
          }
        }
        for (std::uint32_t e = list.firsts_start[k]; e < list.firsts_start[k + 1]; ++e) {
          const std::size_t first = list.firsts[e] * kReduceBlock, end = std::min(p.size(), first + kReduceBlock);
          for (std::size_t i = first; i < end; ++i) p.force[i] = p.torque[i] = Vec3{};
        }
        const std::uint32_t b = list.phase_blocks[k];
        BlockDiagnostics& diag = state.work.block_diagnostics[b];
        diag = BlockDiagnostics{};
        pair_forces_of_block(in, slices, b, vectorised, diag);
        std::atomic_ref<std::uint32_t>(done[b]).store(now, std::memory_order_seq_cst);
        if (sleepers.load(std::memory_order_seq_cst) > 0) std::atomic_ref<std::uint32_t>(done[b]).notify_all();
      }
    }
  }
}

}  // namespace blendem
