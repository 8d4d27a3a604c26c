#pragma once
// The linear spring–dashpot contact with a Coulomb slider (SPEC §2, Eq. 3–4),
// written once and used for particle–particle and particle–wall contacts alike:
// a caller supplies only the contact geometry (normal, overlap, relative
// velocity of the contact point) and the damping coefficient of the pair.
#include "blendem/core/host_device.hpp"
#include "blendem/core/vec3.hpp"

namespace blendem {

struct ContactLaw {
  double stiffness = 0;       // N/m, normal and tangential spring
  double damping_factor = 0;  // dimensionless β: η = β·√(m_eff·k), from restitution
  double friction = 0;        // Coulomb coefficient μ
  bool clamp_normal = true;   // never let the dashpot make the normal force attractive
  double nominal_damping = 0;  // N·s/m: η for partners of their materials' nominal masses
};

// η = β·√(m_eff·k), N·s/m.
BLENDEM_HD inline double damping_coefficient(const ContactLaw& law, double effective_mass) {
  return law.damping_factor * std::sqrt(effective_mass * law.stiffness);
}

struct ContactGeometry {
  Vec3 normal;             // unit, from the partner towards the particle
  double overlap = 0;      // m, > 0
  Vec3 relative_velocity;  // m/s, particle's contact point minus partner's
  double damping = 0;      // N·s/m, η of this contact (damping_coefficient)
};

struct ContactForce {
  Vec3 force;       // N on the particle (normal + tangential)
  Vec3 tangential;  // N, the tangential part, for the torque
  double normal_magnitude = 0;  // N, signed (negative only without the clamp)
};

// Evaluates the contact and advances its tangential spring `tangential_disp`
// (m, kept in the tangent plane) by one step of `dt` seconds.
BLENDEM_HD inline ContactForce evaluate_contact(const ContactLaw& law, const ContactGeometry& g, double dt,
                                                Vec3& tangential_disp) {
  const Vec3 n = g.normal;
  const double damping = g.damping;
  const double vn = dot(g.relative_velocity, n);
  const Vec3 vt = g.relative_velocity - vn * n;

  double fn = law.stiffness * g.overlap - damping * vn;
  if (law.clamp_normal && fn < 0) fn = 0;

  // Turn the spring into the current tangent plane, keeping its length, so that
  // a contact that rolls round the particle does not lose or gain stored energy.
  const double old_length2 = norm2(tangential_disp);
  Vec3 spring = tangential_disp - dot(tangential_disp, n) * n;
  if (old_length2 > 0) {
    const double new_length2 = norm2(spring);
    if (new_length2 > 0) spring = std::sqrt(old_length2 / new_length2) * spring;
  }
  spring += dt * vt;

  Vec3 ft = -law.stiffness * spring - damping * vt;
  const double ft_limit = law.friction * std::fabs(fn);
  const double ft2 = norm2(ft);
  if (ft2 > ft_limit * ft_limit) {
    // Sliding: keep the direction, cap the length, and reset the spring so that
    // it agrees with the capped force (the slider of Eq. 4).
    ft = (ft_limit / std::sqrt(ft2)) * ft;
    spring = (-1.0 / law.stiffness) * (ft + damping * vt);
  }
  tangential_disp = spring;
  return {fn * n + ft, ft, fn};
}

}  // namespace blendem
