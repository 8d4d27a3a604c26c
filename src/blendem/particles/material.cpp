#include "blendem/particles/material.hpp"

#include <stdexcept>

#include "blendem/contact/damping.hpp"
#include "blendem/core/constants.hpp"

namespace blendem {

double Material::mass() const { return density * kPi * diameter * diameter * diameter / 6.0; }
double Material::inertia() const { return 0.4 * mass() * 0.25 * diameter * diameter; }

double effective_youngs_modulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}

double effective_shear_modulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / (2 * (2 - nu1) * (1 + nu1) / e1 + 2 * (2 - nu2) * (1 + nu2) / e2);
}

// The linear law's β is 2·(−ln e)/√(ln²e + π²); Tsuji's √(5/6) makes the
// Hertz spring's rebound velocity-independent and, without the clamp, exactly e.
double hertz_damping_factor(double restitution) {
  return std::sqrt(5.0 / 6.0) * damping_factor_from_restitution(restitution);
}

namespace {

void set_hertz(ContactLaw& law, double e1, double nu1, double e2, double nu2, double restitution) {
  if (!(e1 > 0) || !(e2 > 0))
    throw std::invalid_argument("Hertz–Mindlin needs a positive Young's modulus for every material");
  law.model = ContactModel::hertz_mindlin;
  law.effective_modulus = effective_youngs_modulus(e1, nu1, e2, nu2);
  law.effective_shear_modulus = effective_shear_modulus(e1, nu1, e2, nu2);
  law.damping_factor = hertz_damping_factor(restitution);
  law.stiffness = 0, law.nominal_damping = 0;
}

}  // namespace

const Interaction* MaterialTable::interaction(const std::string& a, const std::string& b) const {
  for (const Interaction& i : interactions)
    if (i.pairs(a, b)) return &i;
  return nullptr;
}

namespace {

// An interaction's value where it gives one, else the two materials' mean.
double pair_value(const Interaction* over, double Interaction::*field, double a, double b) {
  if (over && std::isfinite(over->*field)) return over->*field;
  return 0.5 * (a + b);
}

// The law of two materials; `effective_mass` for the linear dashpot. A finite
// `restitution` or `friction` overrides the pair's (a wall's own values).
ContactLaw pair_of(const MaterialTable& t, const Material& ma, const Material& mb, double effective_mass,
                   double restitution = NAN, double friction = NAN) {
  const Interaction* over = t.interaction(ma.name, mb.name);
  ContactLaw law;
  if (!std::isfinite(restitution))
    restitution = pair_value(over, &Interaction::restitution, ma.restitution, mb.restitution);
  law.restitution = restitution;
  law.friction =
      std::isfinite(friction) ? friction : pair_value(over, &Interaction::friction, ma.friction, mb.friction);
  law.clamp_normal = t.clamp_normal;
  law.liggghts_tangential = t.liggghts_tangential;
  law.rolling = t.rolling;
  law.rolling_damping = t.rolling == RollingModel::epsd ? t.rolling_damping : 0;
  law.rolling_friction = t.rolling == RollingModel::none
                             ? 0
                             : pair_value(over, &Interaction::rolling_friction, ma.rolling_friction,
                                          mb.rolling_friction);
  law.cohesion = t.cohesion;
  law.cohesion_energy_density = t.cohesion == CohesionModel::none
                                    ? 0
                                    : pair_value(over, &Interaction::cohesion_energy_density,
                                                 ma.cohesion_energy_density, mb.cohesion_energy_density);
  if (t.contact_model == ContactModel::hertz_mindlin) {
    set_hertz(law, ma.youngs_modulus, ma.poisson_ratio, mb.youngs_modulus, mb.poisson_ratio, restitution);
    return law;
  }
  law.stiffness = 0.5 * (ma.stiffness + mb.stiffness);
  law.damping_factor = damping_factor_from_restitution(restitution);
  law.nominal_damping = damping_coefficient(law, effective_mass);
  return law;
}

}  // namespace

void MaterialTable::build_pair_laws() {
  const std::size_t n = materials.size();
  pair_law.assign(n * n, {});
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const Material& ma = materials[a];
      const Material& mb = materials[b];
      const double effective_mass = damping_mass == DampingMass::particle
                                        ? 0.5 * (ma.mass() + mb.mass())
                                        : 1.0 / (1.0 / ma.mass() + 1.0 / mb.mass());
      pair_law[a * n + b] = pair_of(*this, ma, mb, effective_mass);
    }
}

ContactLaw wall_material_law(const MaterialTable& table, const Material& material, const Material& wall,
                             double restitution, double friction) {
  return pair_of(table, material, wall, material.mass(), restitution, friction);
}

ContactLaw wall_contact_law(const Material& material, double restitution, double friction, bool clamp_normal,
                            ContactModel model, RollingModel rolling, CohesionModel cohesion,
                            double rolling_damping) {
  // NaN: the bead material's own values with walls (a case of several materials).
  if (std::isnan(restitution)) restitution = material.wall_restitution;
  if (std::isnan(friction)) friction = material.wall_friction;
  ContactLaw law{material.stiffness, damping_factor_from_restitution(restitution), friction, clamp_normal, 0};
  law.restitution = restitution;
  law.rolling = rolling;
  law.rolling_damping = rolling == RollingModel::epsd ? rolling_damping : 0;
  law.rolling_friction = rolling == RollingModel::none ? 0 : material.wall_rolling_friction;
  law.cohesion = cohesion;
  law.cohesion_energy_density = cohesion == CohesionModel::none ? 0 : material.wall_cohesion_energy_density;
  if (model == ContactModel::hertz_mindlin) {
    const bool own = material.wall_youngs_modulus == 0;
    set_hertz(law, material.youngs_modulus, material.poisson_ratio,
              own ? material.youngs_modulus : material.wall_youngs_modulus,
              own ? material.poisson_ratio : material.wall_poisson_ratio, restitution);
    return law;
  }
  law.nominal_damping = damping_coefficient(law, material.mass());
  return law;
}

}  // namespace blendem
