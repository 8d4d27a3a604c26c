#pragma once
// Materials of the particles and the contact laws between them. Users give
// physical quantities; the damping factor is derived here (SPEC §2).
#include <cmath>
#include <string>
#include <vector>

#include "blendem/contact/contact_law.hpp"

namespace blendem {

// Which mass enters η for a particle–particle contact.
enum class DampingMass {
  effective,  // m_i·m_j/(m_i+m_j): the binary collision rebounds with exactly e
  particle,   // the particle mass (mean of the pair), as the paper does
};

struct Material {
  std::string name;
  double density = 2500;        // kg/m³
  double diameter = 1.5e-3;     // m
  double stiffness = 1000;      // N/m
  double restitution = 0.9;     // particle–particle
  double friction = 0.3;        // particle–particle
  double wall_restitution = 0.9;
  double wall_friction = 0.3;
  // Hertz–Mindlin (MaterialTable::contact_model): the elastic constants of the
  // beads and of the walls they meet (0: the walls are of the beads' material).
  double youngs_modulus = 0;   // Pa, E
  double poisson_ratio = 0.25;  // ν, in (−1, 0.5)
  double wall_youngs_modulus = 0;
  double wall_poisson_ratio = 0.25;
  // Rolling resistance (MaterialTable::rolling): μ_r with beads and with walls.
  double rolling_friction = 0;
  double wall_rolling_friction = 0;
  // Cohesion (MaterialTable::cohesion): k_c, J/m³, with beads and with walls.
  double cohesion_energy_density = 0;
  double wall_cohesion_energy_density = 0;

  double mass() const;     // kg
  double inertia() const;  // kg·m², solid sphere
};

// Values calibrated for one pair of materials ([[interaction]]), by the
// materials' names; NaN: the mean of the two materials' own.
struct Interaction {
  std::string a, b;
  double restitution = NAN, friction = NAN, rolling_friction = NAN, cohesion_energy_density = NAN;
  bool pairs(const std::string& x, const std::string& y) const { return (a == x && b == y) || (a == y && b == x); }
};

// Contact laws indexed by particle type pair and by (body, type). A type is
// a group of beads ([[particles]]): its material with the group's mean size.
struct MaterialTable {
  std::vector<Material> materials;
  std::vector<Material> wall_materials;   // what walls are made of (Body::material)
  std::vector<Interaction> interactions;  // overrides of pairs, by material name
  DampingMass damping_mass = DampingMass::effective;
  bool clamp_normal = true;
  ContactModel contact_model = ContactModel::linear;  // every pair's and every wall's
  RollingModel rolling = RollingModel::none;          // every pair's and every wall's
  double rolling_damping = 0.3;  // η_r of EPSD, every pair's and every wall's (assumed)
  bool liggghts_tangential = false;  // LIGGGHTS 3.x's tangential choices, every pair's and every wall's
  CohesionModel cohesion = CohesionModel::none;       // every pair's and every wall's
  std::vector<ContactLaw> pair_law;  // [type_a * count + type_b]

  std::size_t count() const { return materials.size(); }
  const ContactLaw& pair(unsigned a, unsigned b) const { return pair_law[a * materials.size() + b]; }
  // Fills pair_law from the materials: means of the two materials' values,
  // or an interaction's where one names the pair.
  void build_pair_laws();
  // The interaction of two materials by name, or null.
  const Interaction* interaction(const std::string& a, const std::string& b) const;
};

// The law between a particle of `material` and a wall with the given values
// (NaN: the material's wall_restitution, wall_friction).
ContactLaw wall_contact_law(const Material& material, double restitution, double friction, bool clamp_normal,
                            ContactModel model = ContactModel::linear, RollingModel rolling = RollingModel::none,
                            CohesionModel cohesion = CohesionModel::none, double rolling_damping = 0);

// The law between a bead of `material` and a wall of `wall` (another
// material): the two materials' pair law as between beads, the bead's mass
// in the dashpot; restitution and friction, when finite, override.
ContactLaw wall_material_law(const MaterialTable& table, const Material& material, const Material& wall,
                             double restitution, double friction);

// Hertz–Mindlin's effective moduli of two materials (E, ν each), Pa.
double effective_youngs_modulus(double e1, double nu1, double e2, double nu2);
double effective_shear_modulus(double e1, double nu1, double e2, double nu2);
// β of Hertz–Mindlin's damping, γ = β·√(S·m*): 2·√(5/6)·(−ln e)/√(ln²e + π²).
double hertz_damping_factor(double restitution);

}  // namespace blendem
