// `blendem check` for a case of bead groups ([[material]], [[particles]]):
// each group, each pair of groups' law and each wall's, and the time step.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "blendem/app/check_groups.hpp"
#include "blendem/contact/damping.hpp"
#include "blendem/core/constants.hpp"

namespace blendem {
namespace {

std::string size_text(const ParticleGroup& g, const Material& m) {
  char buf[200];
  const double mm = 1e3;
  const SizeDistribution& s = g.size;
  if (!g.sized)
    std::snprintf(buf, sizeof buf, "d = %.4g mm", m.diameter * mm);
  else if (s.kind == SizeKind::normal)
    std::snprintf(buf, sizeof buf, "d normal %.4g ± %.4g mm in [%.4g, %.4g]", s.mean * mm, s.std_dev * mm, s.min * mm,
                  s.max * mm);
  else if (s.kind == SizeKind::lognormal)
    std::snprintf(buf, sizeof buf, "d log-normal median %.4g mm, σ_g %.3g, in [%.4g, %.4g]", s.median * mm,
                  s.geometric_std, s.min * mm, s.max * mm);
  else
    std::snprintf(buf, sizeof buf, "d sieved in %zu classes, %.4g to %.4g mm", s.sieve_mass_fractions.size(),
                  s.sieve_edges.front() * mm, s.sieve_edges.back() * mm);
  std::string out = buf;
  if (g.sized) {
    std::snprintf(buf, sizeof buf, " (volume-mean %.4g mm)", m.diameter * mm);
    out += buf;
  }
  return out;
}

void print_law(const char* what, const ContactLaw& law, const MaterialTable& t, double mass, double radius) {
  if (law.model == ContactModel::hertz_mindlin)
    std::printf("  %-28s E* = %.4g MPa, G* = %.4g MPa, e = %.3g, μ = %.3g", what, law.effective_modulus * 1e-6,
                law.effective_shear_modulus * 1e-6, law.restitution, law.friction);
  else
    std::printf("  %-28s k = %.5g N/m, e = %.3g, μ = %.3g", what, law.stiffness, law.restitution, law.friction);
  if (t.rolling != RollingModel::none) std::printf(", μ_r = %.3g", law.rolling_friction);
  if (t.cohesion == CohesionModel::sjkr) std::printf(", k_c = %.4g J/m³", law.cohesion_energy_density);
  const double duration = law.model == ContactModel::hertz_mindlin
                              ? hertz_contact_duration(mass, radius, law.effective_modulus, 1.0)
                              : contact_duration(law.stiffness, mass, damping_coefficient(law, mass));
  std::printf(", contact time %.4g s%s\n", duration, law.model == ContactModel::hertz_mindlin ? " at 1 m/s" : "");
}

}  // namespace

void print_bead_groups(const Case& c) {
  const Model& model = c.model;
  const MaterialTable& t = model.materials;
  const std::vector<ParticleGroup>& groups = c.particles.groups;
  double total_mass = 0;
  std::printf("bead groups        %zu, %zu beads (the analysis labels each bead by its group)\n", groups.size(),
              c.particles.count);
  for (const ParticleGroup& g : groups) {
    const Material& m = t.materials[g.type];
    const double mass = m.mass() * static_cast<double>(g.count);
    total_mass += mass;
    std::printf("  %-16s %s, %zu beads, %s, ρ = %.4g kg/m³, %.4g kg, starts %s\n", ("'" + g.name + "'").c_str(),
                m.name.c_str(), g.count, size_text(g, m).c_str(), m.density, mass, start_name(g.start));
  }
  std::printf("total mass         %.6g kg (by the mean bead of each group)\n", total_mass);
  const bool hertz = t.contact_model == ContactModel::hertz_mindlin;
  std::printf("contact law        %s (%s); normal force %s\n",
              hertz ? "Hertz–Mindlin" : "linear spring–dashpot",
              hertz ? "docs/CONTACT_LAWS.md" : "SPEC §2",
              t.clamp_normal ? "clamped at 0" : "not clamped (e is met exactly)");
  if (t.liggghts_tangential)
    std::printf("tangential         LIGGGHTS 3.x's: lever R − δ/2, the spring projected, the cap on the spring alone\n");
  if (t.rolling == RollingModel::constant)
    std::printf("rolling resistance constant torque μ_r·R*·F_n (docs/CONTACT_LAWS.md)\n");
  if (t.rolling == RollingModel::epsd)
    std::printf("rolling resistance EPSD spring–dashpot, k_r = 2.25·k_n·μ_r²·R*², capped at μ_r·R*·F_n, η_r = %.3g "
                "(docs/CONTACT_LAWS.md)\n",
                t.rolling_damping);
  if (t.cohesion == CohesionModel::sjkr) std::printf("cohesion           simplified JKR (LIGGGHTS's sjkr)\n");
  std::printf("pairs              (the pair's own [[interaction]], else the means of its two materials)\n");
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a; b < groups.size(); ++b) {
      const Material& ma = t.materials[a];
      const Material& mb = t.materials[b];
      const double mass = 1 / (1 / ma.mass() + 1 / mb.mass());
      const double radius = 1 / (2 / ma.diameter + 2 / mb.diameter);
      const std::string what = groups[a].name + " – " + groups[b].name;
      print_law(what.c_str(), t.pair(static_cast<unsigned>(a), static_cast<unsigned>(b)), t, mass, radius);
    }
  for (std::size_t w = 0; w < model.bodies.size(); ++w) {
    const Body& body = model.bodies[w];
    std::printf("wall '%s'%s\n", body.name.c_str(),
                body.material >= 0 ? (" of " + t.wall_materials[static_cast<std::size_t>(body.material)].name).c_str()
                                   : " (each material's wall_* values)");
    for (std::size_t k = 0; k < groups.size(); ++k) {
      const Material& m = t.materials[k];
      print_law(groups[k].name.c_str(), model.wall(static_cast<unsigned>(w), static_cast<unsigned>(k)), t, m.mass(),
                0.5 * m.diameter);
    }
    if (body.motion.enabled)
      std::printf("  turns at %.4g rpm, ramp %.3g s\n", body.motion.speed * 60 / (2 * kPi), body.motion.ramp_time);
  }
  // The criterion of each group's smallest bead; the case's is the least.
  std::printf("time step          %.4g s; criterion %s = %.4g s, ratio %.2f\n", model.time_step,
              hertz ? "0.2·T_R (Rayleigh) of the smallest bead" : "(π/5)·√(m/k) of the smallest bead (Eq. 15)",
              c.critical_time_step, model.time_step / c.critical_time_step);
  for (const ParticleGroup& g : groups) {
    Material m = t.materials[g.type];
    m.diameter = g.smallest(m.diameter);
    const double crit = hertz ? kRayleighFraction * rayleigh_time(0.5 * m.diameter, m.density, m.youngs_modulus,
                                                                  m.poisson_ratio)
                              : critical_time_step(m.mass(), m.stiffness);
    std::printf("  %-16s smallest d = %.4g mm: %.4g s\n", ("'" + g.name + "'").c_str(), m.diameter * 1e3, crit);
  }
}

}  // namespace blendem
