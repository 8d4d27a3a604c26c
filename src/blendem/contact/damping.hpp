#pragma once
// Damping from restitution (SPEC §2, Eq. 14) and the time scales of a contact.
#include <algorithm>
#include <cmath>

#include "blendem/core/constants.hpp"

namespace blendem {

// β such that η = β·√(m_eff·k) rebounds a binary collision with restitution e.
inline double damping_factor_from_restitution(double restitution) {
  const double ln_e = std::log(restitution);
  return -2.0 * ln_e / std::sqrt(ln_e * ln_e + kPi * kPi);
}

// Damped angular frequency of a contact, rad/s.
inline double damped_frequency(double stiffness, double effective_mass, double damping) {
  const double w0 = std::sqrt(stiffness / effective_mass);
  const double zeta = damping / (2.0 * std::sqrt(stiffness * effective_mass));
  return w0 * std::sqrt(std::max(0.0, 1.0 - zeta * zeta));
}

// Contact duration π/ω_d, s (without the normal-force clamp).
inline double contact_duration(double stiffness, double effective_mass, double damping) {
  return kPi / damped_frequency(stiffness, effective_mass, damping);
}

// Restitution that damping η gives at effective mass m_eff.
inline double restitution_from_damping(double stiffness, double effective_mass, double damping) {
  const double zeta = damping / (2.0 * std::sqrt(stiffness * effective_mass));
  return std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta));
}

// The time-step criterion of Tsuji et al. (Eq. 15): Δt ≤ (π/5)·√(m/k), s.
inline double critical_time_step(double mass, double stiffness) { return kPi / 5.0 * std::sqrt(mass / stiffness); }

// The Rayleigh time of a sphere of radius R, density ρ, Young's modulus E and
// Poisson's ratio ν: T_R = π·R·√(ρ/G)/(0.1631·ν + 0.8766), G = E/(2(1+ν)), s.
inline double rayleigh_time(double radius, double density, double youngs_modulus, double poisson_ratio) {
  const double shear_modulus = youngs_modulus / (2 * (1 + poisson_ratio));
  return kPi * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson_ratio + 0.8766);
}

// The duration of Hertz's elastic impact at approach speed v, of effective
// mass m*, radius R* and modulus E*: 2.868·(m*²/(R*·E*²·v))^(1/5), s.
inline double hertz_contact_duration(double mass, double radius, double modulus, double speed) {
  return 2.868 * std::pow(mass * mass / (radius * modulus * modulus * speed), 0.2);
}

// Hertz–Mindlin's time-step criterion: this fraction of the Rayleigh time
// (the 20% that EDEM and the LIGGGHTS documentation give as the safe end).
inline constexpr double kRayleighFraction = 0.2;

}  // namespace blendem
