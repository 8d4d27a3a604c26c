#include "blendem/io/case_materials.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "blendem/core/constants.hpp"
#include "blendem/core/user_text.hpp"
#include "blendem/io/case_sizes.hpp"

namespace blendem {
namespace {

constexpr Range kRestitution{0, 1, true, false};  // e in (0, 1]
constexpr Range kPoisson{-1, 0.5, true, true};    // ν in (−1, 0.5)
const std::vector<std::string> kSwitchKeys{"contact_law",        "tangential",         "rolling_resistance",
                                           "rolling_damping",    "cohesion",           "normal_force_clamp",
                                           "damping_mass"};
const std::string kRollingLaws = "rolling_resistance = \"constant\" or \"epsd\"";

// A key of one contact law given with another: refused, naming both.
void refuse_other_law(CaseTable& t, const std::vector<std::string>& keys, const std::string& law,
                      const std::string& belongs) {
  for (const std::string& key : keys)
    if (t.has(key)) t.fail(key, "is a key of contact_law = \"" + belongs + "\", not of \"" + law + "\"");
}

// The laws every pair shares: contact_law, tangential, rolling_resistance
// (with EPSD's rolling_damping), cohesion, normal_force_clamp and damping_mass.
void read_switches(CaseTable& t, MaterialTable& table) {
  const std::string law = t.choice("contact_law", "linear", {"linear", "hertz_mindlin"});
  const bool hertz = law == "hertz_mindlin";
  table.contact_model = hertz ? ContactModel::hertz_mindlin : ContactModel::linear;
  if (hertz)
    refuse_other_law(t, {"damping_mass"}, law, "linear");
  else
    table.damping_mass = t.choice("damping_mass", "effective", {"effective", "particle"}) == "particle"
                             ? DampingMass::particle
                             : DampingMass::effective;
  // The tangential spring as LAMMPS's gran/hertz/history writes it, or with LIGGGHTS 3.x's three choices.
  table.liggghts_tangential = t.choice("tangential", "lammps", {"lammps", "liggghts"}) == "liggghts";
  const std::string rolling = t.choice("rolling_resistance", "none", {"none", "constant", "epsd"});
  table.rolling = rolling == "epsd"       ? RollingModel::epsd
                  : rolling == "constant" ? RollingModel::constant
                                          : RollingModel::none;
  if (table.rolling == RollingModel::epsd)
    table.rolling_damping = t.number("rolling_damping", table.rolling_damping, non_negative());
  else if (t.has("rolling_damping"))
    t.fail("rolling_damping", "is a key of rolling_resistance = \"epsd\", not of \"" + rolling + "\"");
  if (t.choice("cohesion", "none", {"none", "sjkr"}) == "sjkr") {
    if (!hertz)
      t.fail("cohesion", "\"sjkr\" needs contact_law = \"hertz_mindlin\": on the linear spring its attraction "
                         "has no pull-off force (docs/CONTACT_LAWS.md)");
    table.cohesion = CohesionModel::sjkr;
  }
  // Hertz–Mindlin meets e only unclamped (docs/CONTACT_LAWS.md), as LIGGGHTS runs it by default.
  table.clamp_normal = t.boolean("normal_force_clamp", !hertz);
}

// A material's values under the table's laws; `none_here` says, in an
// error, where the laws are set ("this material has none", "[contact] sets none").
void read_values(CaseTable& t, const MaterialTable& table, Material& m, const std::string& none_here) {
  m.density = t.quantity("density", dim::density, m.density, positive());
  if (table.contact_model == ContactModel::hertz_mindlin) {
    refuse_other_law(t, {"stiffness"}, "hertz_mindlin", "linear");
    if (!t.has("youngs_modulus")) t.fail("", "contact_law = \"hertz_mindlin\" needs youngs_modulus (Pa)");
    m.youngs_modulus = t.quantity("youngs_modulus", dim::pressure, 0, positive());
    m.poisson_ratio = t.number("poisson_ratio", m.poisson_ratio, kPoisson);
    m.wall_youngs_modulus = t.quantity("wall_youngs_modulus", dim::pressure, m.youngs_modulus, positive());
    m.wall_poisson_ratio = t.number("wall_poisson_ratio", m.poisson_ratio, kPoisson);
  } else {
    refuse_other_law(t, {"youngs_modulus", "poisson_ratio", "wall_youngs_modulus", "wall_poisson_ratio"}, "linear",
                     "hertz_mindlin");
    m.stiffness = t.quantity("stiffness", dim::stiffness, m.stiffness, positive());
  }
  m.restitution = t.number("restitution", m.restitution, kRestitution);
  m.friction = t.number("friction", m.friction, non_negative());
  m.wall_restitution = t.number("wall_restitution", m.wall_restitution, kRestitution);
  m.wall_friction = t.number("wall_friction", m.wall_friction, non_negative());
  if (table.rolling != RollingModel::none) {
    if (!t.has("rolling_friction"))
      t.fail("", std::string("rolling_resistance = \"") +
                     (table.rolling == RollingModel::epsd ? "epsd" : "constant") +
                     "\" needs rolling_friction (μ_r, dimensionless)");
    m.rolling_friction = t.number("rolling_friction", 0, non_negative());
    m.wall_rolling_friction = t.number("wall_rolling_friction", m.rolling_friction, non_negative());
  } else {
    for (const char* key : {"rolling_friction", "wall_rolling_friction"})
      if (t.has(key)) t.fail(key, "is a key of " + kRollingLaws + "; " + none_here);
  }
  if (table.cohesion == CohesionModel::sjkr) {
    if (!t.has("cohesion_energy_density")) t.fail("", "cohesion = \"sjkr\" needs cohesion_energy_density (J/m³)");
    m.cohesion_energy_density = t.quantity("cohesion_energy_density", dim::pressure, 0, non_negative());
    m.wall_cohesion_energy_density =
        t.quantity("wall_cohesion_energy_density", dim::pressure, m.cohesion_energy_density, non_negative());
  } else {
    for (const char* key : {"cohesion_energy_density", "wall_cohesion_energy_density"})
      if (t.has(key)) t.fail(key, "is a key of cohesion = \"sjkr\"; " + none_here);
  }
}

}  // namespace

std::string names_of(const std::vector<Material>& list) {
  std::string out;
  for (const Material& m : list) out += (out.empty() ? "" : ", ") + in_quotes(m.name);
  return out;
}

int material_index(CaseTable& t, const std::string& key, const std::string& name, const std::vector<Material>& list) {
  for (std::size_t k = 0; k < list.size(); ++k)
    if (list[k].name == name) return static_cast<int>(k);
  t.fail(key, "unknown material " + in_quotes(name) + "; the case's materials are " + names_of(list));
}

Material read_material(CaseTable& t, MaterialTable& table) {
  Material m;
  m.name = t.text("name", "glass");
  m.diameter = t.quantity("diameter", dim::length, m.diameter, positive());
  read_switches(t, table);
  read_values(t, table, m, "this material has none");
  t.finish();
  return m;
}

void read_interactions(CaseTable& root, MaterialTable& table) {
  const std::vector<Material>& list = table.wall_materials;
  const std::string none_here = "[contact] sets none";
  for (CaseTable& t : root.array_of_tables("interaction")) {
    const std::vector<std::string> names = t.texts("materials");
    if (names.size() != 2) t.fail("materials", "must name two materials (the same one twice for a material with itself)");
    Interaction in;
    in.a = list[material_index(t, "materials", names[0], list)].name;
    in.b = list[material_index(t, "materials", names[1], list)].name;
    if (table.interaction(in.a, in.b))
      t.fail("materials", "the pair " + in_quotes(in.a) + ", " + in_quotes(in.b) + " has an [[interaction]] already");
    if (t.has("restitution")) in.restitution = t.number("restitution", 0, kRestitution);
    if (t.has("friction")) in.friction = t.number("friction", 0, non_negative());
    if (t.has("rolling_friction")) {
      if (table.rolling == RollingModel::none)
        t.fail("rolling_friction", "is a key of " + kRollingLaws + "; " + none_here);
      in.rolling_friction = t.number("rolling_friction", 0, non_negative());
    }
    if (t.has("cohesion_energy_density")) {
      if (table.cohesion == CohesionModel::none)
        t.fail("cohesion_energy_density", "is a key of cohesion = \"sjkr\"; " + none_here);
      in.cohesion_energy_density = t.quantity("cohesion_energy_density", dim::pressure, 0, non_negative());
    }
    if (std::isnan(in.restitution) && std::isnan(in.friction) && std::isnan(in.rolling_friction) &&
        std::isnan(in.cohesion_energy_density))
      t.fail("", "an [[interaction]] gives at least one of restitution, friction, rolling_friction, "
                 "cohesion_energy_density");
    t.finish();
    table.interactions.push_back(in);
  }
}

// The materials of a case in the groups' form: [[material]] with [contact],
// or one [material] (its laws in it), or none (Table 1's glass).
std::vector<Material> read_material_list(CaseTable& root, MaterialTable& table) {
  const std::string sizes_there = "each [[particles]] group gives its beads' size (diameter or [particles.size])";
  if (root.holds_table("material")) {
    CaseTable t = *root.subtable("material");
    if (t.has("diameter")) t.fail("diameter", sizes_there);
    if (root.has("contact"))
      root.fail("contact", "[contact] goes with a [[material]] list; one [material] holds its laws itself");
    return {read_material(t, table)};
  }
  if (auto c = root.subtable("contact")) {
    read_switches(*c, table);
    c->finish();
  }
  std::vector<Material> list;
  for (CaseTable& t : root.array_of_tables("material")) {
    for (const std::string& key : kSwitchKeys)
      if (t.has(key)) t.fail(key, "is a key of [contact]: in a [[material]] list every pair has the laws of [contact]");
    if (t.has("diameter")) t.fail("diameter", sizes_there);
    if (!t.has("name")) t.fail("", "a [[material]] needs a name (groups, walls and interactions name it)");
    Material m;
    m.name = t.text("name", "");
    if (m.name.empty()) t.fail("name", "must not be empty");
    for (const Material& other : list)
      if (other.name == m.name) t.fail("name", in_quotes(m.name) + " names an earlier [[material]] too");
    read_values(t, table, m, "[contact] sets none");
    t.finish();
    list.push_back(m);
  }
  if (list.empty()) list.push_back(Material{"glass"});
  return list;
}

}  // namespace blendem
