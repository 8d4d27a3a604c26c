#include "blendem/particles/material.hpp"

#include "blendem/contact/damping.hpp"
#include "blendem/core/constants.hpp"

namespace blendem {

double Material::mass() const { return density * kPi * diameter * diameter * diameter / 6.0; }
double Material::inertia() const { return 0.4 * mass() * 0.25 * diameter * diameter; }

void MaterialTable::build_pair_laws() {
  const std::size_t n = materials.size();
  pair_law.assign(n * n, {});
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const Material& ma = materials[a];
      const Material& mb = materials[b];
      ContactLaw& law = pair_law[a * n + b];
      law.stiffness = 0.5 * (ma.stiffness + mb.stiffness);
      law.damping_factor = damping_factor_from_restitution(0.5 * (ma.restitution + mb.restitution));
      law.friction = 0.5 * (ma.friction + mb.friction);
      law.clamp_normal = clamp_normal;
      const double effective_mass = damping_mass == DampingMass::particle
                                        ? 0.5 * (ma.mass() + mb.mass())
                                        : 1.0 / (1.0 / ma.mass() + 1.0 / mb.mass());
      law.nominal_damping = damping_coefficient(law, effective_mass);
    }
}

ContactLaw wall_contact_law(const Material& material, double restitution, double friction, bool clamp_normal) {
  ContactLaw law{material.stiffness, damping_factor_from_restitution(restitution), friction, clamp_normal, 0};
  law.nominal_damping = damping_coefficient(law, material.mass());
  return law;
}

}  // namespace blendem
