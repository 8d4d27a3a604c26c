#include "blendem/integrate/pair_slice.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>

// One binary for every x86-64 machine: the loader picks the widest clone the
// CPU runs (AVX-512, AVX2, SSE2). Contraction into FMA is off for the whole
// build (CMakeLists), so every clone rounds as the scalar kernel does.
#if defined(__x86_64__) && !defined(BLENDEM_NATIVE_BUILD) && defined(__GNUC__) && !defined(__clang__)
#define BLENDEM_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define BLENDEM_SIMD_CLONES
#endif

namespace blendem {

bool load_slice_laws(PairSliceIn& in) {
  const unsigned laws = in.type_count * in.type_count;
  if (laws > kSliceLaws) return false;
  for (unsigned l = 0; l < laws; ++l) {
    in.stiffness[l] = in.laws[l].stiffness;
    in.damping_factor[l] = in.laws[l].damping_factor;
    in.friction[l] = in.laws[l].friction;
    in.nominal_damping[l] = in.laws[l].nominal_damping;
    in.effective_modulus[l] = in.laws[l].effective_modulus;
    in.effective_shear_modulus[l] = in.laws[l].effective_shear_modulus;
    in.rolling_friction[l] = in.laws[l].rolling_friction;
    in.rolling_damping[l] = in.laws[l].rolling_damping;
    in.cohesion_energy_density[l] = in.laws[l].cohesion_energy_density;
  }
  return true;
}

bool pair_slice_vectorised() {
#if defined(BLENDEM_NATIVE_BUILD) || !defined(__x86_64__) || !defined(__GNUC__) || defined(__clang__)
  return true;  // built for this CPU, or no clones: the compiler's own choice
#else
  return __builtin_cpu_supports("avx2");
#endif
}

namespace {

// v where the mask is all ones, +0 where it is zero (any v, NaN included).
inline double masked(double v, std::uint64_t mask) {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) & mask);
}

// The case's switches as template parameters, so that no select on a loop
// invariant is left in the loop (GCC 12 does not vectorise it otherwise). With
// one material the law index is 0 and the types are not read at all (16-bit
// gathers do not exist); with nominal masses η is the law's. With one radius
// for all (kUniform) the partner's is not read, and the deepest contact is
// taken by its overlap and divided once a row (below).
template <bool kOneType, bool kNominal, bool kParticleMass, bool kUniform, bool kHertz, RollingModel kRoll,
          bool kCohesion>
__attribute__((always_inline)) inline void evaluate_rows(const PairSliceIn& in, std::uint32_t slice,
                                                         SliceSums& out) {
  constexpr std::uint32_t L = kSliceRows;
  constexpr bool kRolling = kRoll != RollingModel::none, kEpsd = kRoll == RollingModel::epsd;
  // The history of a slot: the tangential spring, and with EPSD the rolling one.
  constexpr std::size_t W = kEpsd ? kRollingHistory : kTangentialHistory;
  // With EPSD the rows' masses are read for the rolling inertia.
  constexpr bool kRowMass = !kNominal || kEpsd;
  const ParticleView& p = in.particles;
  const std::uint16_t* __restrict type = p.type;
  const double* __restrict radius = p.radius;
  const double* __restrict inv_mass = p.inv_mass;
  const double* __restrict pos = &p.position[0].x;
  const double* __restrict vel = &p.velocity[0].x;
  const double* __restrict spin = &p.angular_velocity[0].x;
  const double* __restrict law_k = in.stiffness;
  const double* __restrict law_beta = in.damping_factor;
  const double* __restrict law_mu = in.friction;
  const double* __restrict law_eta = in.nominal_damping;
  const double* __restrict law_E = in.effective_modulus;
  const double* __restrict law_G = in.effective_shear_modulus;
  const double* __restrict law_mur = in.rolling_friction;
  const double* __restrict law_etar = in.rolling_damping;
  const double* __restrict law_kc = in.cohesion_energy_density;
  const unsigned types = in.type_count;
  const double dt = in.dt;
  // The clamp as a floor (−∞: none), a select the lanes can take.
  const double fn_floor = in.clamp_normal ? 0.0 : -INFINITY;
  const double R_all = in.uniform_radius;

  // The rows' own numbers, read once for the whole slice. A lane with no row
  // stands for the slice's first row; all its slots are padding.
  alignas(64) std::int32_t own[L];
  alignas(64) double Ri_[L], xi_[L], yi_[L], zi_[L], vxi_[L], vyi_[L], vzi_[L], wxi_[L], wyi_[L], wzi_[L], mi_[L];
  alignas(64) double fx[L], fy[L], fz[L], tx[L], ty[L], tz[L], deepest[L];
  alignas(64) std::uint32_t contacts[L], partner[L];
  // A column's reactions on the partners, scattered after its lanes are done.
  alignas(64) double rfx[L], rfy[L], rfz[L], rtx[L], rty[L], rtz[L];
  Vec3* __restrict force = p.force;
  Vec3* __restrict torque = p.torque;
  for (std::uint32_t l = 0; l < L; ++l) {
    const std::uint32_t row = in.list.lane_row[slice * L + l];
    const std::uint32_t i = row != kNoRow ? row : in.list.lane_row[slice * L];
    own[l] = static_cast<std::int32_t>(i);
    // With one radius, or the nominal masses, the rows' own are not read.
    if constexpr (!kUniform) Ri_[l] = radius[i];
    xi_[l] = pos[3 * i], yi_[l] = pos[3 * i + 1], zi_[l] = pos[3 * i + 2];
    vxi_[l] = vel[3 * i], vyi_[l] = vel[3 * i + 1], vzi_[l] = vel[3 * i + 2];
    wxi_[l] = spin[3 * i], wyi_[l] = spin[3 * i + 1], wzi_[l] = spin[3 * i + 2];
    if constexpr (kRowMass) mi_[l] = inv_mass[i];
  }
  // Zeroed in vector stores: as initialisers or as a loop that GCC turns into
  // memset, they became seven `rep stos` a slice, 3% of the pair phase
  // (CMakeLists keeps the loop a loop).
#pragma omp simd
  for (std::uint32_t l = 0; l < L; ++l) {
    fx[l] = fy[l] = fz[l] = tx[l] = ty[l] = tz[l] = deepest[l] = 0;
    contacts[l] = partner[l] = 0;
  }

  const std::size_t base = in.list.slice_start[slice];
  const std::uint32_t width = static_cast<std::uint32_t>((in.list.slice_start[slice + 1] - base) / L);
  const std::uint32_t touch_width = in.list.touch_width ? in.list.touch_width[slice] : width;
  // Columns from live_width on hold zero springs (ListView): their test
  // reads the partners' positions alone. After the slice, one past its last
  // column with a touching pair, at least the touch width.
  const std::uint32_t live_width = in.list.live_width ? in.list.live_width[slice] : width;
  std::uint32_t live_after = touch_width;
  for (std::uint32_t k = 0; k < width; ++k) {
    const std::uint32_t* __restrict partners = in.list.neighbors + base + k * L;
    double* __restrict spring = in.list.springs + W * (base + k * L);
    // A column past the slice's touch width held pairs apart at the build;
    // while they are still apart with zero springs, evaluating it would add
    // ±0 everywhere and store +0 over +0, so it is skipped: the same bits.
    if (k >= touch_width) {
      std::uint64_t touch = 0, held = 0;
#pragma omp simd reduction(| : touch)
      for (std::uint32_t l = 0; l < L; ++l) {
        const std::int32_t i = own[l], j = static_cast<std::int32_t>(partners[l]);
        const std::int32_t j3 = 3 * j;
        const double reach = (kUniform ? R_all : Ri_[l]) + (kUniform ? R_all : radius[j]);
        const double dx = xi_[l] - pos[j3], dy = yi_[l] - pos[j3 + 1], dz = zi_[l] - pos[j3 + 2];
        const double dist2 = dx * dx + dy * dy + dz * dz;
        touch |= static_cast<std::uint64_t>((dist2 < reach * reach) & (j != i));
      }
      if (k < live_width) {
#pragma omp simd reduction(| : held)
        for (std::uint32_t v = 0; v < W * L; ++v) held |= std::bit_cast<std::uint64_t>(spring[v]);
      }
      if ((touch | held) == 0) continue;
      // Evaluated, the column keeps a spring only where a pair touches.
      if (touch != 0) live_after = k + 1;
    }
#pragma omp simd
    for (std::uint32_t l = 0; l < L; ++l) {
      // Signed 32-bit indices: what the x86 gathers take (a list refuses more
      // than 2³¹ slots long before).
      const std::int32_t i = own[l], j = static_cast<std::int32_t>(partners[l]);
      const std::int32_t j3 = 3 * j;
      const double Ri = kUniform ? R_all : Ri_[l], Rj = kUniform ? R_all : radius[j];
      const double dx = xi_[l] - pos[j3], dy = yi_[l] - pos[j3 + 1], dz = zi_[l] - pos[j3 + 2];
      const double reach = Ri + Rj;
      const double dist2 = dx * dx + dy * dy + dz * dz;
      const bool touching = (dist2 < reach * reach) & (j != i);  // a slot that pads the row lists the row itself

      const double dist = std::sqrt(dist2);
      const double inv = 1.0 / dist;
      const double nx = inv * dx, ny = inv * dy, nz = inv * dz;
      const double overlap = reach - dist;

      // Contact-point velocities: v + ω × (∓R·n).
      const double ax = -Ri * nx, ay = -Ri * ny, az = -Ri * nz;
      const double bx = Rj * nx, by = Rj * ny, bz = Rj * nz;
      const double wix = wxi_[l], wiy = wyi_[l], wiz = wzi_[l];
      const double wjx = spin[j3], wjy = spin[j3 + 1], wjz = spin[j3 + 2];
      const double uix = vxi_[l] + (wiy * az - wiz * ay), uiy = vyi_[l] + (wiz * ax - wix * az),
                   uiz = vzi_[l] + (wix * ay - wiy * ax);
      const double ujx = vel[j3] + (wjy * bz - wjz * by), ujy = vel[j3 + 1] + (wjz * bx - wjx * bz),
                   ujz = vel[j3 + 2] + (wjx * by - wjy * bx);
      const double gx = uix - ujx, gy = uiy - ujy, gz = uiz - ujz;

      const std::int32_t law = kOneType ? 0 : static_cast<std::int32_t>(type[i] * types + type[j]);
      const double r_eff = kHertz || kRolling ? Ri * Rj / reach : 0.0;  // R*
      ContactCoefficients c;
      if constexpr (kHertz) {
        c = hertz_mindlin_coefficients(law_E[law], law_G[law], law_beta[law], r_eff, 1.0 / (mi_[l] + inv_mass[j]),
                                       overlap);
      } else if constexpr (kNominal) {
        c = linear_coefficients(law_k[law], law_eta[law]);
      } else {
        const double k_n = law_k[law];
        const double m_eff =
            kParticleMass ? 0.5 * (1.0 / mi_[l] + 1.0 / inv_mass[j]) : 1.0 / (mi_[l] + inv_mass[j]);
        c = linear_coefficients(k_n, law_beta[law] * std::sqrt(m_eff * k_n));
      }
      const double cohesion = kCohesion ? -law_kc[law] * sjkr_pair_area(dist, Ri, Rj) : 0.0;
      // contact_force, its body in line (contact_force_body.inc says why).
      const double friction = law_mu[law];
      const double t0x = spring[l], t0y = spring[L + l], t0z = spring[2 * L + l];
      constexpr bool add_cohesion = kCohesion;
      constexpr bool liggghts = false;  // LIGGGHTS's choices take the scalar kernel (pair_phase.cpp)
#include "blendem/contact/contact_force_body.inc"

      // The rolling couple on the row (the partner takes −).
      double mrx = 0, mry = 0, mrz = 0;
      RollingParts roll{};
      if constexpr (kEpsd) {
        const double inertia = rolling_inertia(mi_[l], Ri, inv_mass[j], Rj);
        roll = epsd_rolling_torque(law_mur[law], law_etar[law], r_eff, c.kn, overlap, inertia, nx, ny, nz,
                                   wix - wjx, wiy - wjy, wiz - wjz, dt, spring[3 * L + l], spring[4 * L + l],
                                   spring[5 * L + l]);
        mrx = roll.tx, mry = roll.ty, mrz = roll.tz;
      } else if constexpr (kRolling) {
        const Vec3 couple =
            constant_rolling_torque(law_mur[law], r_eff, c.kn * overlap, nx, ny, nz, wix - wjx, wiy - wjy, wiz - wjz);
        mrx = couple.x, mry = couple.y, mrz = couple.z;
      }

      // A pair apart keeps a zero spring and adds +0, which changes no sum
      // that starts at +0. Masks rather than selects: GCC turns this many
      // selects on one condition back into branches, and then vectorises nothing.
      const std::uint64_t mask = touching ? ~std::uint64_t{0} : 0;
      spring[l] = masked(sx, mask);
      spring[L + l] = masked(sy, mask);
      spring[2 * L + l] = masked(sz, mask);
      if constexpr (kEpsd) {
        spring[3 * L + l] = masked(roll.mx, mask);
        spring[4 * L + l] = masked(roll.my, mask);
        spring[5 * L + l] = masked(roll.mz, mask);
      }
      const double cfx = masked(fn * nx + ftx, mask), cfy = masked(fn * ny + fty, mask),
                   cfz = masked(fn * nz + ftz, mask);
      // The tangential force's torque, then the rolling couple on top (as the scalar kernel adds it).
      const double ttx = ay * ftz - az * fty, tty = az * ftx - ax * ftz, ttz = ax * fty - ay * ftx;
      const double ctx = masked(kRolling ? ttx + mrx : ttx, mask), cty = masked(kRolling ? tty + mry : tty, mask),
                   ctz = masked(kRolling ? ttz + mrz : ttz, mask);
      fx[l] += cfx, fy[l] += cfy, fz[l] += cfz;
      tx[l] += ctx, ty[l] += cty, tz[l] += ctz;
      // The partner's side, bit for bit what its own entry of a full list
      // would give: the normal and the spring reversed negate every product.
      // With one radius its lever is the row's reversed, and so its torque
      // the row's own, exactly.
      rfx[l] = -cfx, rfy[l] = -cfy, rfz[l] = -cfz;
      if constexpr (kUniform && !kRolling) {
        rtx[l] = ctx, rty[l] = cty, rtz[l] = ctz;
      } else if constexpr (kUniform) {
        rtx[l] = masked(ttx - mrx, mask), rty[l] = masked(tty - mry, mask), rtz[l] = masked(ttz - mrz, mask);
      } else {
        const double px = -(by * ftz - bz * fty), py = -(bz * ftx - bx * ftz), pz = -(bx * fty - by * ftx);
        rtx[l] = masked(kRolling ? px - mrx : px, mask), rty[l] = masked(kRolling ? py - mry : py, mask);
        rtz[l] = masked(kRolling ? pz - mrz : pz, mask);
      }
      // Uniform radii: the overlap itself, its division deferred. Rounding is
      // monotonic, so the largest overlap over the same divisor gives the
      // same largest fraction, bit for bit; only between two overlaps whose
      // fractions round alike may the partner named differ (a diagnostic).
      const double smaller = Ri < Rj ? Ri : Rj;
      const double fraction = touching ? (kUniform ? overlap : overlap / (2.0 * smaller)) : -1.0;
      contacts[l] += fraction >= 0;
      const bool deeper = fraction > deepest[l];
      const std::uint32_t take = 0u - static_cast<std::uint32_t>(deeper);
      deepest[l] = deeper ? fraction : deepest[l];
      partner[l] = (partner[l] & ~take) | (static_cast<std::uint32_t>(j) & take);
    }
    // In lane order, one lane at a time: two lanes may share a partner. A
    // lane apart or padding adds ±0, which changes no sum that started at +0
    // (cheaper than the branch, which the contacts make unpredictable).
    for (std::uint32_t l = 0; l < L; ++l) {
      const std::uint32_t j = partners[l];
      force[j].x += rfx[l], force[j].y += rfy[l], force[j].z += rfz[l];
      torque[j].x += rtx[l], torque[j].y += rty[l], torque[j].z += rtz[l];
    }
  }
  for (std::uint32_t l = 0; l < L; ++l) {
    out.fx[l] = fx[l], out.fy[l] = fy[l], out.fz[l] = fz[l];
    out.tx[l] = tx[l], out.ty[l] = ty[l], out.tz[l] = tz[l];
    out.deepest[l] = kUniform ? deepest[l] / (2.0 * R_all) : deepest[l];
    out.contacts[l] = contacts[l], out.partner[l] = partner[l];
  }
  // Atomic: the slices ahead are prefetched by their width (pair_phase.cpp), from
  // whichever thread is before them.
  if (in.list.live_width) std::atomic_ref(in.list.live_width[slice]).store(live_after, std::memory_order_relaxed);
}

}  // namespace

void evaluate_pair_slice_scalar(const PairSliceIn& in, std::uint32_t slice, SliceSums& out) {
  constexpr std::uint32_t L = kSliceRows;
  const ParticleView& p = in.particles;
  std::uint32_t own[L];
  for (std::uint32_t l = 0; l < L; ++l) {
    const std::uint32_t row = in.list.lane_row[slice * L + l];
    own[l] = row != kNoRow ? row : in.list.lane_row[slice * L];
    out.fx[l] = out.fy[l] = out.fz[l] = out.tx[l] = out.ty[l] = out.tz[l] = out.deepest[l] = 0;
    out.contacts[l] = out.partner[l] = 0;
  }
  const std::size_t base = in.list.slice_start[slice];
  const std::uint32_t width = static_cast<std::uint32_t>((in.list.slice_start[slice + 1] - base) / L);
  PairContact c[L];
  // The live width (ListView): one past the last column with a touching pair, at least the touch width.
  std::uint32_t live_after = in.list.touch_width ? in.list.touch_width[slice] : 0;
  for (std::uint32_t k = 0; k < width; ++k) {
    const std::uint32_t* partners = in.list.neighbors + base + k * L;
    for (std::uint32_t l = 0; l < L; ++l) {
      c[l] = pair_contact_of(own[l], partners[l], base + k * L + l, p, in.list, in.laws, in.type_count,
                             in.particle_damping_mass, in.nominal_masses, in.dt);
      if (!c[l].touching) continue;
      live_after = std::max(live_after, k + 1);
      out.fx[l] += c[l].force.x, out.fy[l] += c[l].force.y, out.fz[l] += c[l].force.z;
      out.tx[l] += c[l].torque.x, out.ty[l] += c[l].torque.y, out.tz[l] += c[l].torque.z;
      ++out.contacts[l];
      if (c[l].overlap_fraction > out.deepest[l]) out.deepest[l] = c[l].overlap_fraction, out.partner[l] = partners[l];
    }
    for (std::uint32_t l = 0; l < L; ++l) {
      if (!c[l].touching) continue;
      p.force[partners[l]] += -c[l].force;
      p.torque[partners[l]] += c[l].partner_torque;
    }
  }
  if (in.list.live_width) std::atomic_ref(in.list.live_width[slice]).store(live_after, std::memory_order_relaxed);
}

namespace {

// The case's switches picked once a slice: the template with no test left in its loop.
template <bool kHertz, RollingModel kRolling, bool kCohesion>
__attribute__((always_inline)) inline void dispatch_rows(const PairSliceIn& in, std::uint32_t slice, SliceSums& out) {
  const bool one = in.type_count == 1, nominal = in.nominal_masses, mean = in.particle_damping_mass;
  const bool uniform = in.uniform_radius > 0;
  if constexpr (kHertz) {  // m* from the beads' masses: no nominal η, no paper's mass
    if (one && uniform) return evaluate_rows<true, false, false, true, true, kRolling, kCohesion>(in, slice, out);
    if (one) return evaluate_rows<true, false, false, false, true, kRolling, kCohesion>(in, slice, out);
    return evaluate_rows<false, false, false, false, true, kRolling, kCohesion>(in, slice, out);
  } else {
    if (one && nominal && uniform) return evaluate_rows<true, true, false, true, false, kRolling, kCohesion>(in, slice, out);
    if (one && nominal) return evaluate_rows<true, true, false, false, false, kRolling, kCohesion>(in, slice, out);
    if (one && mean) return evaluate_rows<true, false, true, false, false, kRolling, kCohesion>(in, slice, out);
    if (one) return evaluate_rows<true, false, false, false, false, kRolling, kCohesion>(in, slice, out);
    if (nominal) return evaluate_rows<false, true, false, false, false, kRolling, kCohesion>(in, slice, out);
    if (mean) return evaluate_rows<false, false, true, false, false, kRolling, kCohesion>(in, slice, out);
    evaluate_rows<false, false, false, false, false, kRolling, kCohesion>(in, slice, out);
  }
}

// One function (with its clones) for each law and its extras: GCC vectorises
// a handful of inlined loop bodies in one function, not forty (all forty in
// one function once left the linear law's loop scalar, 3× slower).
#define BLENDEM_LAW_ENTRY(name, hertz, rolling, cohesion)                              \
  BLENDEM_SIMD_CLONES void name(const PairSliceIn& in, std::uint32_t slice, SliceSums& out) { \
    dispatch_rows<hertz, rolling, cohesion>(in, slice, out);                           \
  }
constexpr RollingModel kNoRolling = RollingModel::none, kConstantRolling = RollingModel::constant,
                       kEpsdRolling = RollingModel::epsd;
BLENDEM_LAW_ENTRY(linear_rows, false, kNoRolling, false)
BLENDEM_LAW_ENTRY(linear_rolling_rows, false, kConstantRolling, false)
BLENDEM_LAW_ENTRY(linear_epsd_rows, false, kEpsdRolling, false)
BLENDEM_LAW_ENTRY(linear_cohesion_rows, false, kNoRolling, true)
BLENDEM_LAW_ENTRY(linear_rolling_cohesion_rows, false, kConstantRolling, true)
BLENDEM_LAW_ENTRY(linear_epsd_cohesion_rows, false, kEpsdRolling, true)
BLENDEM_LAW_ENTRY(hertz_rows, true, kNoRolling, false)
BLENDEM_LAW_ENTRY(hertz_rolling_rows, true, kConstantRolling, false)
BLENDEM_LAW_ENTRY(hertz_epsd_rows, true, kEpsdRolling, false)
BLENDEM_LAW_ENTRY(hertz_cohesion_rows, true, kNoRolling, true)
BLENDEM_LAW_ENTRY(hertz_rolling_cohesion_rows, true, kConstantRolling, true)
BLENDEM_LAW_ENTRY(hertz_epsd_cohesion_rows, true, kEpsdRolling, true)
#undef BLENDEM_LAW_ENTRY

using RowsEntry = void (*)(const PairSliceIn&, std::uint32_t, SliceSums&);
// [Hertz–Mindlin][rolling: none, constant, EPSD][cohesion]
constexpr RowsEntry kRowsEntries[2][3][2] = {
    {{linear_rows, linear_cohesion_rows},
     {linear_rolling_rows, linear_rolling_cohesion_rows},
     {linear_epsd_rows, linear_epsd_cohesion_rows}},
    {{hertz_rows, hertz_cohesion_rows},
     {hertz_rolling_rows, hertz_rolling_cohesion_rows},
     {hertz_epsd_rows, hertz_epsd_cohesion_rows}},
};

}  // namespace

void evaluate_pair_slice(const PairSliceIn& in, std::uint32_t slice, SliceSums& out) {
  kRowsEntries[in.hertz_mindlin][static_cast<int>(in.rolling)][in.cohesion](in, slice, out);
}

}  // namespace blendem
