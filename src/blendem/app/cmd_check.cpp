// `blendem check`: validates a case and prints what follows from it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "blendem/app/check_groups.hpp"
#include "blendem/app/commands.hpp"
#include "blendem/app/memory_estimate.hpp"
#include "blendem/contact/damping.hpp"
#include "blendem/core/constants.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/io/case_file.hpp"

namespace blendem {
namespace {

// A coarse bead must still pass where the original beads flowed: a gap that
// admits the original beads but is narrower than kOpenGap coarse diameters
// catches and wedges coarse beads that the originals slip through
// (docs/RESULTS.md, the coarse-grain checks).
constexpr double kOpenGap = 3;

// A gap narrower than a bead pinches every bead the blade sweeps into it by
// (d − gap) in all: with soft springs that is the deepest contact of the run
// (docs/GUARDS.md).
std::string pinch_note(const Clearance& g, double d) {
  if (g.gap >= d) return "";
  char buf[160];
  std::snprintf(buf, sizeof buf, "  <- narrower than a bead: one caught there overlaps its faces by %.3g%% of d in all",
                100 * (d - g.gap) / d);
  return buf;
}

void print_motion(const Body& body) {
  if (!body.motion.enabled) return;
  std::printf("  turns at %.4g rpm about (%.3g, %.3g, %.3g) through (%.4g, %.4g, %.4g) m, ramp %.3g s\n",
              body.motion.speed * 60 / (2 * kPi), body.motion.axis.x, body.motion.axis.y, body.motion.axis.z,
              body.motion.axis_point.x, body.motion.axis_point.y, body.motion.axis_point.z, body.motion.ramp_time);
}

// The size distribution asked for, and the beads drawn from it.
void print_sizes(const Case& c) {
  const SizeDistribution& s = c.size;
  const double mm = 1e3;
  if (s.kind == SizeKind::fixed) std::printf("sizes              one diameter, %.4g mm\n", s.diameter * mm);
  if (s.kind == SizeKind::normal)
    std::printf("sizes              normal by number: mean %.4g mm, std %.4g mm, cut at %.4g and %.4g mm\n",
                s.mean * mm, s.std_dev * mm, s.min * mm, s.max * mm);
  if (s.kind == SizeKind::lognormal)
    std::printf("sizes              log-normal by number: median %.4g mm, σ_g %.4g, cut at %.4g and %.4g mm\n",
                s.median * mm, s.geometric_std, s.min * mm, s.max * mm);
  if (s.kind == SizeKind::sieve) {
    std::printf("sizes              sieve classes by mass:");
    for (std::size_t k = 0; k < s.sieve_mass_fractions.size(); ++k)
      std::printf(" %.4g–%.4g mm %.3g%s", s.sieve_edges[k] * mm, s.sieve_edges[k + 1] * mm,
                  s.sieve_mass_fractions[k], k + 1 < s.sieve_mass_fractions.size() ? "," : "\n");
  }
  // Drawn as placing them will (a million beads in a few tens of ms).
  if (c.particles.count > 10'000'000) return;
  const std::vector<double> d = bead_diameters(c.particles);
  if (d.empty()) return;
  const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
  std::printf("  drawn            %zu beads of %.4g to %.4g mm, volume-mean d = %.4g mm (the analysis cells' d)\n",
              d.size(), *lo * mm, *hi * mm, volume_mean_diameter(d) * mm);
}

void print_clearances(const std::vector<Clearance>& gaps, double original_d, double coarse_d) {
  if (gaps.empty()) return;
  const bool coarse = coarse_d != original_d;
  std::printf(coarse ? "  clearances       (gap: original beads across, coarse beads across)\n"
                     : "clearances         (gap: beads across)\n");
  for (const Clearance& g : gaps) {
    if (!coarse) {
      std::printf("  %-46s %6.3g mm: %5.2g%s\n", g.what, g.gap * 1e3, g.gap / original_d,
                  pinch_note(g, original_d).c_str());
      continue;
    }
    const bool admits_original = g.gap >= original_d, opens_coarse = g.gap >= kOpenGap * coarse_d;
    const bool caught = admits_original && !opens_coarse;
    std::printf("    %-46s %6.3g mm: %5.2g, %5.2g%s\n", g.what, g.gap * 1e3, g.gap / original_d, g.gap / coarse_d,
                caught ? "  <- under 3 coarse beads: they can be caught where the originals pass" : "");
  }
}

void print_linear_contacts(const Case& c) {
  const Model& model = c.model;
  const Material& m = model.materials.materials[0];
  const double mass = m.mass(), k = m.stiffness;
  const bool paper = model.materials.damping_mass == DampingMass::particle;
  const double pp_mass = paper ? mass : 0.5 * mass;
  const double pp_eta = damping_factor_from_restitution(m.restitution) * std::sqrt(pp_mass * k);
  const double pp_e = restitution_from_damping(k, 0.5 * mass, pp_eta);
  std::printf("contact law        linear spring–dashpot, k = %.6g N/m (SPEC §2)\n", k);
  std::printf("damping mass mode  %s\n", paper ? "particle (the paper's: m in Eq. 14 for every contact)"
                                               : "effective (m·m/(m+m) for particle pairs)");
  std::printf("η particle–particle  %.6g N·s/m  (binary rebound e = %.4g)\n", pp_eta, pp_e);
  std::printf("contact time p–p     %.6g s\n", contact_duration(k, 0.5 * mass, pp_eta));
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    const double eta = model.wall(static_cast<unsigned>(b), 0).damping_factor * std::sqrt(mass * k);
    std::printf("η particle–wall '%s'  %.6g N·s/m  (e = %.3g, μ = %.3g, contact time %.6g s)\n", body.name.c_str(),
                eta, body.restitution, body.friction, contact_duration(k, mass, eta));
    print_motion(body);
  }
  std::printf("time step          %.4g s; criterion (π/5)·√(m/k) = %.4g s (Eq. 15), ratio %.2f\n", model.time_step,
              c.critical_time_step, model.time_step / c.critical_time_step);
}

void print_hertz_contacts(const Case& c) {
  const Model& model = c.model;
  const Material& m = model.materials.materials[0];
  const ContactLaw& pp = model.materials.pair(0, 0);
  const double R = 0.5 * m.diameter, mass = m.mass();
  std::printf("contact law        Hertz–Mindlin, E = %.4g MPa, ν = %.3g (docs/CONTACT_LAWS.md); normal force %s\n",
              m.youngs_modulus * 1e-6, m.poisson_ratio,
              model.materials.clamp_normal ? "clamped at 0" : "not clamped (e is met exactly)");
  std::printf("particle–particle  E* = %.4g MPa, G* = %.4g MPa, R* = %.4g mm, m* = %.6g kg, e = %.3g, μ = %.3g\n",
              pp.effective_modulus * 1e-6, pp.effective_shear_modulus * 1e-6, 0.5 * R * 1e3, 0.5 * mass,
              m.restitution, m.friction);
  std::printf("  contact time     %.4g s at 0.1 m/s, %.4g s at 1 m/s (elastic Hertz impact)\n",
              hertz_contact_duration(0.5 * mass, 0.5 * R, pp.effective_modulus, 0.1),
              hertz_contact_duration(0.5 * mass, 0.5 * R, pp.effective_modulus, 1.0));
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const Body& body = model.bodies[b];
    const ContactLaw& w = model.wall(static_cast<unsigned>(b), 0);
    std::printf("particle–wall '%s'  E* = %.4g MPa, e = %.3g, μ = %.3g, contact time %.4g s at 1 m/s\n",
                body.name.c_str(), w.effective_modulus * 1e-6, body.restitution, body.friction,
                hertz_contact_duration(mass, R, w.effective_modulus, 1.0));
    print_motion(body);
  }
  const double tr = rayleigh_time(R, m.density, m.youngs_modulus, m.poisson_ratio);
  std::printf("time step          %.4g s; Rayleigh time T_R = %.4g s, criterion 0.2·T_R = %.4g s, ratio %.2f\n",
              model.time_step, tr, c.critical_time_step, model.time_step / c.critical_time_step);
}

void print_one_material(const Case& c) {
  const Model& model = c.model;
  const Material& m = model.materials.materials[0];
  const double mass = m.mass();
  std::printf("particles          %zu of d = %.4g mm, ρ = %.4g kg/m³\n", c.particles.count, m.diameter * 1e3,
              m.density);
  if (c.sized) print_sizes(c);
  std::printf("particle mass      %.6g kg   (moment of inertia %.4g kg·m²)%s\n", mass, m.inertia(),
              c.sized ? " of the volume-mean bead" : "");
  std::printf("total mass         %.6g kg\n", mass * c.particles.count);
  if (model.materials.contact_model == ContactModel::hertz_mindlin)
    print_hertz_contacts(c);
  else
    print_linear_contacts(c);
  if (model.materials.liggghts_tangential)
    std::printf("tangential         LIGGGHTS 3.x's: lever R − δ/2, the spring projected, the cap on the spring alone\n");
  if (model.materials.rolling == RollingModel::constant)
    std::printf("rolling resistance constant torque μ_r·R*·F_n, μ_r = %.3g with beads, %.3g with walls\n",
                m.rolling_friction, m.wall_rolling_friction);
  if (model.materials.rolling == RollingModel::epsd)
    std::printf("rolling resistance EPSD spring–dashpot (k_r = 2.25·k_n·μ_r²·R*², capped at μ_r·R*·F_n), "
                "μ_r = %.3g with beads, %.3g with walls, η_r = %.3g\n",
                m.rolling_friction, m.wall_rolling_friction, model.materials.rolling_damping);
  if (model.materials.cohesion == CohesionModel::sjkr)
    std::printf("cohesion           simplified JKR (LIGGGHTS's sjkr): k_c = %.4g J/m³ with beads, %.4g with walls\n",
                m.cohesion_energy_density, m.wall_cohesion_energy_density);
}

}  // namespace

int check_command(const std::string& case_file) {
  Case c;
  try {
    c = load_case(case_file);
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  }
  const Model& model = c.model;
  const Material& m = model.materials.materials[0];
  const double mass = m.mass(), k = m.stiffness, g = norm(model.gravity);
  std::printf("case '%s' (%s) is valid\n\n", c.name.c_str(), case_file.c_str());
  if (c.coarse_grain != 1) {
    const Material& o = c.original_material;
    const double group = std::pow(c.coarse_grain, 3);
    std::printf(
        "coarse grain       l = %.4g: each coarse bead stands for l³ = %.4g original beads "
        "(docs/COARSE_GRAIN.md)\n",
        c.coarse_grain, group);
    std::printf("  original beads   %zu of d = %.4g mm, m = %.6g kg, k = %.6g N/m\n", c.original_count,
                o.diameter * 1e3, o.mass(), o.stiffness);
    std::printf(
        "  coarse beads     %zu of d = l·d = %.4g mm, m = l³·m = %.6g kg, k = l³·k = %.6g N/m (η = l³·η; "
        "e, μ and Δt unchanged)\n",
        c.particles.count, m.diameter * 1e3, m.mass(), m.stiffness);
    std::printf("  mass represented %.6g kg of %.6g kg asked (the count is rounded)\n", m.mass() * c.particles.count,
                o.mass() * c.original_count);
    std::printf(
        "  analysis         cells from the original d (%.4g mm), N_rand counts coarse beads; top layer %.4g mm\n",
        o.diameter * 1e3, c.analysis.surface.depth * 1e3);
    if (!c.fill_bed.empty()) std::printf("  starting bed     built from %s\n", c.fill_bed.c_str());
    print_clearances(c.mixer_clearances, o.diameter, m.diameter);
    std::printf("\nthe coarse system that runs:\n");
  }
  const bool grouped = !c.particles.groups.empty();
  if (grouped)
    print_bead_groups(c);
  else
    print_one_material(c);
  std::printf("steps              %.0f for %.4g s\n", std::round(c.duration / model.time_step), c.duration);
  const bool hertz = model.materials.contact_model == ContactModel::hertz_mindlin;
  // The overlap under a load F on a wall: F/k, or Hertz's (3F/(4E*·√R))^(2/3).
  const auto overlap_under = [&](double force) {
    if (!hertz) return force / k;
    const ContactLaw& wall = model.bodies.empty() ? model.materials.pair(0, 0) : model.wall(0, 0);
    return std::pow(3 * force / (4 * wall.effective_modulus * std::sqrt(0.5 * m.diameter)), 2.0 / 3.0);
  };
  std::printf("resting bead       overlap %s = %.4g µm (%.3g%% of d)%s\n", hertz ? "(3mg/(4E*·√R))^⅔" : "m·g/k",
              overlap_under(mass * g) * 1e6, 100 * overlap_under(mass * g) / m.diameter,
              grouped ? (" of a bead of '" + c.particles.groups[0].name + "'").c_str() : "");
  // Bed height from the floor area of the container (else the domain) at a
  // random-packing fraction.
  Vec3 extent = model.domain_max - model.domain_min;
  for (const Body& body : model.bodies)
    if (body.is_container) extent = body.bounds_max - body.bounds_min;
  const double floor_area = extent.x * extent.z;
  const double height = c.particles.count * kPi * std::pow(c.bead_diameter, 3) / 6 / (0.6 * floor_area);
  const double layers = height / m.diameter;
  std::printf(
      "bed under its weight ≈ %.3g mm high (packing 0.6 over %.4g × %.4g mm); bottom overlap ≈ %.3g µm "
      "(%.3g%% of d)\n",
      height * 1e3, extent.x * 1e3, extent.z * 1e3, overlap_under(layers * mass * g) * 1e6,
      100 * overlap_under(layers * mass * g) / m.diameter);
  std::printf("neighbor skin      %.4g mm, re-sort every %u rebuilds\n", model.neighbor.skin * 1e3,
              model.neighbor.resort_every);
  const double largest = c.largest_diameter;
  if (c.coarse_grain == 1) print_clearances(c.mixer_clearances, largest, largest);
  const MemoryEstimate memory = estimate_memory(c);
  const std::uint64_t machine = machine_memory_bytes();
  std::printf("memory             about %s at the peak (beads %s, cells %s, SDF grids %s); this machine has %s\n",
              memory_text(memory.total()).c_str(), memory_text(memory.beads).c_str(),
              memory_text(memory.cells).c_str(), memory_text(memory.grids).c_str(),
              machine ? memory_text(static_cast<double>(machine)).c_str() : "an unknown amount");
  std::fflush(stdout);
  try {
    check_memory_fits(c);  // as `run` refuses it
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace blendem
