#pragma once
// The contact laws, written once and used by every kernel: the scalar and the
// SIMD pair kernels and the wall kernel (integrate/contact_kernels.hpp,
// integrate/pair_slice.cpp). A law is two small pieces:
//  - its coefficients at this overlap (normal and tangential stiffness and
//    damping): `linear_coefficients` (SPEC §2, Eq. 3–4: constant k and η) or
//    `hertz_mindlin_coefficients` (Hertz normal, Mindlin tangential, damping
//    from restitution as LIGGGHTS and EDEM write it, docs/CONTACT_LAWS.md);
//  - `contact_force`, the spring–dashpot with its tangential spring turned into
//    the tangent plane and a Coulomb slider, the same for both laws.
// Both take plain numbers and use selects, not branches, so that a SIMD loop
// runs them lane by lane with the same rounding as the scalar call (the loop
// includes contact_force's body, contact_force_body.inc, rather than call it).
#include <cmath>
#include <cstdint>

#include "blendem/core/host_device.hpp"
#include "blendem/core/vec3.hpp"

namespace blendem {

enum class ContactModel : std::uint8_t { linear, hertz_mindlin };
// Rolling resistance: none, a constant directional torque ("type A" of Ai
// et al. 2011, LIGGGHTS's `cdt`), or the elastic–plastic spring–dashpot
// ("type C", LIGGGHTS's `epsd`), which keeps a rolling spring per contact.
enum class RollingModel : std::uint8_t { none, constant, epsd };
// Cohesion: none, or the simplified JKR that LIGGGHTS ships (`cohesion sjkr`):
// an attraction k_c·A over the area A where the two surfaces cross.
enum class CohesionModel : std::uint8_t { none, sjkr };

struct ContactLaw {
  double stiffness = 0;       // N/m, normal and tangential spring (linear)
  // Dimensionless β from restitution. Linear: η = β·√(m_eff·k). Hertz–Mindlin:
  // γ = β·√(S·m*) for S = S_n and S_t (β = 2·√(5/6)·(−ln e)/√(ln²e + π²)).
  double damping_factor = 0;
  double friction = 0;        // Coulomb coefficient μ
  bool clamp_normal = true;   // never let the dashpot make the normal force attractive
  double nominal_damping = 0;  // N·s/m: η for partners of their materials' nominal masses (linear)
  ContactModel model = ContactModel::linear;
  double effective_modulus = 0;        // Pa, E* = 1/((1−ν₁²)/E₁ + (1−ν₂²)/E₂) (Hertz–Mindlin)
  double effective_shear_modulus = 0;  // Pa, G* = 1/(2(2−ν₁)(1+ν₁)/E₁ + 2(2−ν₂)(1+ν₂)/E₂)
  RollingModel rolling = RollingModel::none;
  double rolling_friction = 0;  // μ_r, dimensionless: the torque is μ_r·R*·k_n·δ (EPSD: its cap)
  double rolling_damping = 0;   // η_r, EPSD's dashpot as a fraction of critical, C_r = η_r·2·√(I_r·k_r)
  CohesionModel cohesion = CohesionModel::none;
  double cohesion_energy_density = 0;  // J/m³, k_c: the attraction is k_c·A
  double restitution = 0;  // e as given, for reports (the kernels use damping_factor)
  // LIGGGHTS 3.x's tangential choices instead of LAMMPS's (docs/CONTACT_LAWS.md):
  // the lever and the contact point at R − δ/2, the spring projected without
  // keeping its length, the Coulomb cap on the spring alone with no dashpot while sliding.
  bool liggghts_tangential = false;
};

// The lever arm from a bead's centre to the contact point: R, or with
// LIGGGHTS's choices R − δ/2.
BLENDEM_HD BLENDEM_FORCE_INLINE inline double contact_lever(double radius, double overlap, bool liggghts) {
  return liggghts ? radius - 0.5 * overlap : radius;
}

// η = β·√(m_eff·k), N·s/m (linear).
BLENDEM_HD inline double damping_coefficient(const ContactLaw& law, double effective_mass) {
  return law.damping_factor * std::sqrt(effective_mass * law.stiffness);
}

// A contact's springs and dashpots at its present overlap.
struct ContactCoefficients {
  double kn, gn;  // N/m and N·s/m, normal: F_n = kn·δ − gn·v_n
  double kt, gt;  // N/m and N·s/m, tangential: F_t = −kt·s − gt·v_t
};

BLENDEM_HD BLENDEM_FORCE_INLINE inline ContactCoefficients linear_coefficients(double stiffness, double damping) {
  return {stiffness, damping, stiffness, damping};
}

// Hertz normal and Mindlin tangential stiffness at overlap δ, with the
// effective radius R* and mass m* of the pair (a wall: the bead's own):
// S_n = 2E*·√(R*δ), S_t = 8G*·√(R*δ), k_n = ⅔·S_n (so F_n = 4/3·E*·√R*·δ^{3/2}),
// k_t = S_t, γ = β·√(S·m*).
BLENDEM_HD BLENDEM_FORCE_INLINE inline ContactCoefficients hertz_mindlin_coefficients(
    double effective_modulus, double effective_shear_modulus, double damping_factor, double effective_radius,
    double effective_mass, double overlap) {
  const double contact_radius = std::sqrt(effective_radius * overlap);
  const double sn = 2.0 * effective_modulus * contact_radius;
  const double st = 8.0 * effective_shear_modulus * contact_radius;
  return {(2.0 / 3.0) * sn, damping_factor * std::sqrt(sn * effective_mass), st,
          damping_factor * std::sqrt(st * effective_mass)};
}

// The contact's force from its coefficients: overlap δ, unit normal n (from
// the partner towards the particle), relative velocity g of the contact point,
// the tangential spring s of the last step (m). Returns the signed normal
// magnitude fn, the tangential force ft and the spring advanced to this step.
// The normal force is floored at `fn_floor` (0 with the clamp, −∞ without).
// With `add_cohesion`, `cohesion` (N, ≤ 0) is added to the normal force after
// the floor, and so also lowers the Coulomb limit, as LIGGGHTS adds it (a
// flag, not +0: F_n = −0 must stay −0 without cohesion, bit for bit). With
// `liggghts`, LIGGGHTS 3.x's projection and cap (ContactLaw::liggghts_tangential).
// Its body is contact_force_body.inc, which the SIMD pair loop includes.
struct ContactForceParts {
  double fn, ftx, fty, ftz;  // N
  double sx, sy, sz;         // m, the spring after this step
};

BLENDEM_HD BLENDEM_FORCE_INLINE inline ContactForceParts contact_force(ContactCoefficients c, double friction,
                                                                       double fn_floor, double overlap, double nx,
                                                                       double ny, double nz, double gx, double gy,
                                                                       double gz, double dt, double t0x, double t0y,
                                                                       double t0z, bool add_cohesion = false,
                                                                       double cohesion = 0, bool liggghts = false) {
#include "blendem/contact/contact_force_body.inc"
  return {fn, ftx, fty, ftz, sx, sy, sz};
}

// The constant directional rolling torque on the particle: μ_r·R*·F_el
// against the relative spin w = ω − ω_partner, its twist about n removed
// (the partner takes the opposite). F_el = k_n·δ, the elastic normal force.
// Zero while w is.
BLENDEM_HD BLENDEM_FORCE_INLINE inline Vec3 constant_rolling_torque(double rolling_friction, double effective_radius,
                                                                    double elastic_normal, double nx, double ny,
                                                                    double nz, double wx, double wy, double wz) {
  const double w2 = wx * wx + wy * wy + wz * wz;
  const double scale = w2 > 0 ? -rolling_friction * effective_radius * elastic_normal / std::sqrt(w2) : 0.0;
  const double rx = scale * wx, ry = scale * wy, rz = scale * wz;
  const double along = rx * nx + ry * ny + rz * nz;
  return {rx - along * nx, ry - along * ny, rz - along * nz};
}

// The EPSD rolling spring–dashpot ("type C" of Ai et al. 2011, as LIGGGHTS's
// `epsd` writes it). The rolling spring m (N·m, on the particle) is turned
// into the tangent plane keeping its length, as the tangential spring is, then
// advanced by −k_r·w_r·dt, w_r the relative spin w with its twist about n
// removed, and capped at full mobilisation μ_r·R*·F_el (F_el = k_n·δ). Below
// the cap a dashpot −C_r·w_r adds to it, at the cap none. k_r = 2.25·k_n·μ_r²·R*²,
// C_r = η_r·2·√(I_r·k_r), I_r the pair's rolling inertia (rolling_inertia).
// Selects, not branches, as contact_force's body.
struct RollingParts {
  double tx, ty, tz;  // N·m, the couple on the particle (the partner takes −)
  double mx, my, mz;  // N·m, the rolling spring after this step
};
BLENDEM_HD BLENDEM_FORCE_INLINE inline RollingParts epsd_rolling_torque(
    double rolling_friction, double rolling_damping, double effective_radius, double kn, double overlap,
    double rolling_inertia, double nx, double ny, double nz, double wx, double wy, double wz, double dt, double m0x,
    double m0y, double m0z) {
  const double wn = wx * nx + wy * ny + wz * nz;
  const double rx = wx - wn * nx, ry = wy - wn * ny, rz = wz - wn * nz;
  const double old_length2 = m0x * m0x + m0y * m0y + m0z * m0z;
  const double mn = m0x * nx + m0y * ny + m0z * nz;
  double mx = m0x - mn * nx, my = m0y - mn * ny, mz = m0z - mn * nz;
  const double new_length2 = mx * mx + my * my + mz * mz;
  const double root = std::sqrt(old_length2 / new_length2);
  const double rescale = ((old_length2 > 0) & (new_length2 > 0)) ? root : 1.0;
  const double lever = rolling_friction * effective_radius;
  const double kr = 2.25 * kn * lever * lever;
  const double step = kr * dt;
  mx = rescale * mx - step * rx, my = rescale * my - step * ry, mz = rescale * mz - step * rz;
  const double limit = lever * kn * overlap;
  const double m2 = mx * mx + my * my + mz * mz;
  const bool full = m2 > limit * limit;
  const double cap = limit / std::sqrt(m2);
  mx = full ? cap * mx : mx, my = full ? cap * my : my, mz = full ? cap * mz : mz;
  const double cr = full ? 0.0 : rolling_damping * 2.0 * std::sqrt(rolling_inertia * kr);
  return {mx - cr * rx, my - cr * ry, mz - cr * rz, mx, my, mz};
}

// The rolling inertia of a pair, kg·m²: 1/(1/(I₁ + m₁R₁²) + 1/(I₂ + m₂R₂²)),
// solid spheres (I + mR² = 1.4·m·R²), from the inverse masses; a wall: the
// bead's own, inv_mass_j = 0.
BLENDEM_HD BLENDEM_FORCE_INLINE inline double rolling_inertia(double inv_mass_i, double ri, double inv_mass_j,
                                                             double rj) {
  return 1.4 / (inv_mass_i / (ri * ri) + inv_mass_j / (rj * rj));
}

// The simplified JKR's areas, m²: where two spheres at centre distance r cross,
// π/4·(−(r−R₁−R₂)(r+R₁−R₂)(r−R₁+R₂)(r+R₁+R₂))/r²; a sphere and a plane at
// distance d from its centre, π·(R² − d²).
BLENDEM_HD BLENDEM_FORCE_INLINE inline double sjkr_pair_area(double r, double ri, double rj) {
  return -0.7853981633974483 * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj)) / (r * r);
}
BLENDEM_HD BLENDEM_FORCE_INLINE inline double sjkr_wall_area(double radius, double distance) {
  return 3.141592653589793 * (radius * radius - distance * distance);
}

struct ContactGeometry {
  Vec3 normal;             // unit, from the partner towards the particle
  double overlap = 0;      // m, > 0
  Vec3 relative_velocity;  // m/s, particle's contact point minus partner's
  double damping = 0;      // N·s/m, η of this contact (linear: damping_coefficient)
  double effective_radius = 0;  // m, R* = R₁R₂/(R₁+R₂); a wall: the bead's R (Hertz–Mindlin)
  double effective_mass = 0;    // kg, m* = m₁m₂/(m₁+m₂); a wall: the bead's m (Hertz–Mindlin)
  Vec3 relative_spin{};         // rad/s, ω − ω_partner (rolling resistance)
  double rolling_inertia = 0;   // kg·m², I_r (EPSD)
  double cohesion_area = 0;     // m², where the surfaces cross (cohesion)
};

struct ContactForce {
  Vec3 force;       // N on the particle (normal + tangential)
  Vec3 tangential;  // N, the tangential part, for the torque
  double normal_magnitude = 0;  // N, signed (negative only without the clamp)
  Vec3 rolling_torque;  // N·m on the particle (the partner takes the opposite)
};

BLENDEM_HD BLENDEM_FORCE_INLINE inline ContactCoefficients coefficients_of(const ContactLaw& law,
                                                                          const ContactGeometry& g) {
  return law.model == ContactModel::hertz_mindlin
             ? hertz_mindlin_coefficients(law.effective_modulus, law.effective_shear_modulus, law.damping_factor,
                                          g.effective_radius, g.effective_mass, g.overlap)
             : linear_coefficients(law.stiffness, g.damping);
}

// Evaluates the contact and advances its tangential spring `tangential_disp`
// (m, kept in the tangent plane) by one step of `dt` seconds, and with EPSD
// its rolling spring `rolling_spring` (N·m).
BLENDEM_HD inline ContactForce evaluate_contact(const ContactLaw& law, const ContactGeometry& g, double dt,
                                                Vec3& tangential_disp, Vec3* rolling_spring = nullptr) {
  const Vec3 n = g.normal, v = g.relative_velocity;
  const ContactCoefficients c = coefficients_of(law, g);
  const double floor = law.clamp_normal ? 0.0 : -INFINITY;
  Vec3& s = tangential_disp;
  const bool cohesive = law.cohesion != CohesionModel::none;
  const ContactForceParts f =
      contact_force(c, law.friction, floor, g.overlap, n.x, n.y, n.z, v.x, v.y, v.z, dt, s.x, s.y, s.z, cohesive,
                    cohesive ? -law.cohesion_energy_density * g.cohesion_area : 0.0, law.liggghts_tangential);
  s = {f.sx, f.sy, f.sz};
  const Vec3 ft{f.ftx, f.fty, f.ftz};
  const double fn = f.fn;
  ContactForce out{fn * n + ft, ft, fn, {}};
  if (law.rolling == RollingModel::constant)
    out.rolling_torque = constant_rolling_torque(law.rolling_friction, g.effective_radius, c.kn * g.overlap, n.x, n.y,
                                                 n.z, g.relative_spin.x, g.relative_spin.y, g.relative_spin.z);
  if (law.rolling == RollingModel::epsd && rolling_spring) {
    Vec3& m = *rolling_spring;
    const RollingParts r = epsd_rolling_torque(law.rolling_friction, law.rolling_damping, g.effective_radius, c.kn,
                                               g.overlap, g.rolling_inertia, n.x, n.y, n.z, g.relative_spin.x,
                                               g.relative_spin.y, g.relative_spin.z, dt, m.x, m.y, m.z);
    m = {r.mx, r.my, r.mz};
    out.rolling_torque = {r.tx, r.ty, r.tz};
  }
  return out;
}

}  // namespace blendem
