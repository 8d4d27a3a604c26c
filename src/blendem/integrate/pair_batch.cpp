#include "blendem/integrate/pair_batch.hpp"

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

bool load_batch_laws(PairBatchIn& in) {
  const unsigned laws = in.type_count * in.type_count;
  if (laws > kPairBatchLaws) return false;
  for (unsigned l = 0; l < laws; ++l) {
    in.stiffness[l] = in.laws[l].stiffness;
    in.damping_factor[l] = in.laws[l].damping_factor;
    in.friction[l] = in.laws[l].friction;
    in.nominal_damping[l] = in.laws[l].nominal_damping;
  }
  return true;
}

bool pair_batch_vectorised() {
#if defined(BLENDEM_NATIVE_BUILD) || !defined(__x86_64__) || !defined(__GNUC__) || defined(__clang__)
  return true;  // built for this CPU, or no clones: the compiler's own choice
#else
  return __builtin_cpu_supports("avx2");
#endif
}

namespace {

// The case's switches as template parameters, so that no select on a loop
// invariant is left in the loop (GCC 12 does not vectorise it otherwise). With
// one material the law index is 0 and the types are not read at all (16-bit
// gathers do not exist); with nominal masses η is the law's.
template <bool kOneType, bool kNominal, bool kParticleMass>
__attribute__((always_inline)) inline void evaluate_entries(const PairBatchIn& in, std::uint32_t first,
                                                            std::uint32_t count, const std::uint32_t* __restrict owner,
                                                            PairBatchOut& out) {
  const ParticleView& p = in.particles;
  const std::uint16_t* __restrict type = p.type;
  const double* __restrict radius = p.radius;
  const double* __restrict inv_mass = p.inv_mass;
  const double* __restrict pos = &p.position[0].x;
  const double* __restrict vel = &p.velocity[0].x;
  const double* __restrict spin = &p.angular_velocity[0].x;
  const std::uint32_t* __restrict neighbors = in.neighbors + first;
  // The springs go through the batch's own arrays, one per component: unit
  // strides, where reading and writing the list's interleaved x, y, z in place
  // keeps GCC from vectorising the loop.
  const Vec3* __restrict springs = in.tangential + first;
  for (std::uint32_t e = 0; e < count; ++e)
    out.sx[e] = springs[e].x, out.sy[e] = springs[e].y, out.sz[e] = springs[e].z;
  const double* __restrict law_k = in.stiffness;
  const double* __restrict law_beta = in.damping_factor;
  const double* __restrict law_mu = in.friction;
  const double* __restrict law_eta = in.nominal_damping;
  const unsigned types = in.type_count;
  const bool clamp = in.clamp_normal;
  const double dt = in.dt;
  // The clamp as a floor (−∞: none), a select the lanes can take.
  const double fn_floor = clamp ? 0.0 : -INFINITY;

#pragma omp simd
  for (std::uint32_t e = 0; e < count; ++e) {
    // Signed 32-bit indices: what the x86 gathers take (the list refuses more
    // than 2³¹ entries long before).
    const std::int32_t i = static_cast<std::int32_t>(owner[e]), j = static_cast<std::int32_t>(neighbors[e]);
    const std::int32_t i3 = 3 * i, j3 = 3 * j;
    const double Ri = radius[i], Rj = radius[j];
    const double dx = pos[i3] - pos[j3], dy = pos[i3 + 1] - pos[j3 + 1], dz = pos[i3 + 2] - pos[j3 + 2];
    const double reach = Ri + Rj;
    const double dist2 = dx * dx + dy * dy + dz * dz;
    const bool touching = dist2 < reach * reach;

    const double dist = std::sqrt(dist2);
    const double inv = 1.0 / dist;
    const double nx = inv * dx, ny = inv * dy, nz = inv * dz;
    const double overlap = reach - dist;

    // Contact-point velocities: v + ω × (∓R·n).
    const double ax = -Ri * nx, ay = -Ri * ny, az = -Ri * nz;
    const double bx = Rj * nx, by = Rj * ny, bz = Rj * nz;
    const double wix = spin[i3], wiy = spin[i3 + 1], wiz = spin[i3 + 2];
    const double wjx = spin[j3], wjy = spin[j3 + 1], wjz = spin[j3 + 2];
    const double uix = vel[i3] + (wiy * az - wiz * ay), uiy = vel[i3 + 1] + (wiz * ax - wix * az),
                 uiz = vel[i3 + 2] + (wix * ay - wiy * ax);
    const double ujx = vel[j3] + (wjy * bz - wjz * by), ujy = vel[j3 + 1] + (wjz * bx - wjx * bz),
                 ujz = vel[j3 + 2] + (wjx * by - wjy * bx);
    const double gx = uix - ujx, gy = uiy - ujy, gz = uiz - ujz;

    const std::int32_t law = kOneType ? 0 : static_cast<std::int32_t>(type[i] * types + type[j]);
    const double k = law_k[law];
    double damping;
    if constexpr (kNominal) {
      damping = law_eta[law];
    } else {
      const double m_eff =
          kParticleMass ? 0.5 * (1.0 / inv_mass[i] + 1.0 / inv_mass[j]) : 1.0 / (inv_mass[i] + inv_mass[j]);
      damping = law_beta[law] * std::sqrt(m_eff * k);
    }

    // evaluate_contact, with its branches as selects.
    const double vn = gx * nx + gy * ny + gz * nz;
    const double vtx = gx - vn * nx, vty = gy - vn * ny, vtz = gz - vn * nz;
    double fn = k * overlap - damping * vn;
    fn = fn < fn_floor ? fn_floor : fn;

    const double t0x = out.sx[e], t0y = out.sy[e], t0z = out.sz[e];
    const double old_length2 = t0x * t0x + t0y * t0y + t0z * t0z;
    const double tn = t0x * nx + t0y * ny + t0z * nz;
    double sx = t0x - tn * nx, sy = t0y - tn * ny, sz = t0z - tn * nz;
    const double new_length2 = sx * sx + sy * sy + sz * sz;
    const double root = std::sqrt(old_length2 / new_length2);
    const double rescale = ((old_length2 > 0) & (new_length2 > 0)) ? root : 1.0;
    sx = rescale * sx, sy = rescale * sy, sz = rescale * sz;
    sx += dt * vtx, sy += dt * vty, sz += dt * vtz;

    const double mk = -k;
    double ftx = mk * sx - damping * vtx, fty = mk * sy - damping * vty, ftz = mk * sz - damping * vtz;
    const double ft_limit = law_mu[law] * std::fabs(fn);
    const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
    const bool sliding = ft2 > ft_limit * ft_limit;
    const double cap = ft_limit / std::sqrt(ft2);
    const double cx = cap * ftx, cy = cap * fty, cz = cap * ftz;
    const double back = -1.0 / k;
    ftx = sliding ? cx : ftx, fty = sliding ? cy : fty, ftz = sliding ? cz : ftz;
    sx = sliding ? back * (cx + damping * vtx) : sx;
    sy = sliding ? back * (cy + damping * vty) : sy;
    sz = sliding ? back * (cz + damping * vtz) : sz;

    out.sx[e] = touching ? sx : 0.0;
    out.sy[e] = touching ? sy : 0.0;
    out.sz[e] = touching ? sz : 0.0;
    // Zeros for a pair apart, so that the rows sum every entry without a branch.
    out.fx[e] = touching ? fn * nx + ftx : 0.0;
    out.fy[e] = touching ? fn * ny + fty : 0.0;
    out.fz[e] = touching ? fn * nz + ftz : 0.0;
    out.tx[e] = touching ? ay * ftz - az * fty : 0.0;
    out.ty[e] = touching ? az * ftx - ax * ftz : 0.0;
    out.tz[e] = touching ? ax * fty - ay * ftx : 0.0;
    const double smaller = Ri < Rj ? Ri : Rj;
    out.fraction[e] = touching ? overlap / (2.0 * smaller) : -1.0;
  }
  Vec3* __restrict springs_out = in.tangential + first;
  for (std::uint32_t e = 0; e < count; ++e) springs_out[e] = Vec3{out.sx[e], out.sy[e], out.sz[e]};
}

}  // namespace

BLENDEM_SIMD_CLONES
void evaluate_pair_batch(const PairBatchIn& in, std::uint32_t first, std::uint32_t count,
                         const std::uint32_t* __restrict owner, PairBatchOut& out) {
  const bool one = in.type_count == 1, nominal = in.nominal_masses, mean = in.particle_damping_mass;
  if (one && nominal) return evaluate_entries<true, true, false>(in, first, count, owner, out);
  if (one && mean) return evaluate_entries<true, false, true>(in, first, count, owner, out);
  if (one) return evaluate_entries<true, false, false>(in, first, count, owner, out);
  if (nominal) return evaluate_entries<false, true, false>(in, first, count, owner, out);
  if (mean) return evaluate_entries<false, false, true>(in, first, count, owner, out);
  evaluate_entries<false, false, false>(in, first, count, owner, out);
}

}  // namespace blendem
