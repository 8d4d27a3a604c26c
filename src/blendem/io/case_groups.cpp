#include "blendem/io/case_groups.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

#include "blendem/core/user_text.hpp"
#include "blendem/io/case_materials.hpp"
#include "blendem/io/case_sizes.hpp"

namespace blendem {
namespace {

GroupStart start_of(const std::string& word) {
  for (int k = 0; k < static_cast<int>(std::size(kGroupStartNames)); ++k)
    if (word == kGroupStartNames[k]) return static_cast<GroupStart>(k);
  return GroupStart::random;
}

// Jittered by up to ±j in each coordinate, two nearest sites close by up to
// 2j along a cube edge (cubic) and 2√2·j along a face diagonal (fcc).
double approach_factor(bool fcc) { return fcc ? std::sqrt(2.0) : 1.0; }
// 0.05·d, or less where the spacing leaves less room.
double default_jitter(double spacing, double d, bool fcc) {
  return std::min(0.05 * d, 0.45 * (spacing - d) / approach_factor(fcc));
}

}  // namespace

bool has_bead_groups(const CaseTable& root) { return root.holds_array("material") || root.holds_array("particles"); }

BeadGroups read_bead_groups(CaseTable& root, MaterialTable& table) {
  const std::vector<Material> list = read_material_list(root, table);
  table.wall_materials = list;
  read_interactions(root, table);
  if (root.holds_table("particles"))
    root.fail("particles", "with a [[material]] list give the beads as [[particles]] groups, each naming its "
                           "material (cases/reference.toml)");
  std::optional<double> total_mass;
  bool fcc = false;  // the boxes' lattices are of [placement]'s kind
  if (auto p = root.subtable("placement")) {
    total_mass = p->optional_quantity("total_mass", dim::mass, positive());
    fcc = p->choice("lattice", "cubic", {"cubic", "fcc"}) == "fcc";
  }
  BeadGroups out;
  std::vector<CaseTable> tables = root.array_of_tables("particles");
  if (tables.empty()) root.fail("", "the case has no [[particles]] groups");
  int fractions = 0, axis = -1;
  double fraction_sum = 0;
  double volume_sum = 0;  // Σ N·E[d³]
  table.materials.clear();
  for (std::size_t k = 0; k < tables.size(); ++k) {
    CaseTable& t = tables[k];
    ParticleGroup g;
    g.type = static_cast<unsigned>(k);
    if (!t.has("material") && list.size() > 1)
      t.fail("", "give material: one of " + names_of(list));
    const int mi = material_index(t, "material", t.text("material", list[0].name), list);
    Material m = list[static_cast<std::size_t>(mi)];
    g.name = t.text("name", m.name);
    // The name labels the group's rows in mixing.csv (a CSV field) and its beads in the report.
    if (g.name.empty() || g.name.find_first_of(",\"\n\r") != std::string::npos || g.name == "x" ||
        g.name == "y" || g.name == "z" || g.name == "mean")
      t.fail(t.has("name") ? "name" : "material",
             "a group's name labels its rows in mixing.csv: not empty, no comma, quote or line break, and "
             "not x, y, z or mean");
    for (const ParticleGroup& other : out.groups)
      if (other.name == g.name)
        t.fail(t.has("name") ? "name" : "", in_quotes(g.name) + " names an earlier group too; give each group a name");
    if (auto st = t.subtable("size")) {
      if (t.has("diameter")) t.fail("diameter", "the sizes are given in [particles.size]; give only one of the two");
      g.size = read_size_distribution(*st);
      g.sized = g.size.kind != SizeKind::fixed;
      m.diameter = g.sized ? expected_volume_mean_diameter(g.size) : g.size.diameter;
    } else {
      m.diameter = t.quantity("diameter", dim::length, m.diameter, positive());
    }
    const double bead_mass = m.mass();  // of the mean bead volume
    const int given = t.has("count") + t.has("mass") + t.has("mass_fraction");
    if (given != 1) t.fail("", given == 0 ? "give one of count, mass and mass_fraction" : "give only one of count, mass and mass_fraction");
    if (t.has("count")) {
      g.count = static_cast<std::size_t>(t.integer("count", 1, 1, 50'000'000));
    } else {
      double mass = 0;
      std::string key = "mass";
      if (t.has("mass")) {
        mass = t.quantity("mass", dim::mass, 0, positive());
      } else {
        key = "mass_fraction";
        const double f = t.number("mass_fraction", 0, {0, 1, true, false});
        if (!total_mass) t.fail("mass_fraction", "is a share of placement.total_mass; give it (kg)");
        ++fractions;
        fraction_sum += f;
        mass = f * *total_mass;
      }
      const double n = std::round(mass / bead_mass);
      if (n < 1 || n > 50e6) {
        std::ostringstream why;
        why.precision(4);
        why << "makes " << (n < 1 ? "less than one bead" : "more than 5·10⁷ beads") << " (a bead of the mean volume is "
            << bead_mass << " kg)";
        t.fail(key, why.str());
      }
      g.count = static_cast<std::size_t>(n);
    }
    g.start = start_of(t.choice("start", "random", {std::begin(kGroupStartNames), std::end(kGroupStartNames)}));
    if (g.start == GroupStart::box) {
      if (!t.has("region_min") || !t.has("region_max"))
        t.fail("start", "\"box\" needs region_min and region_max (m): the box the group starts in");
      g.box_min = t.vector("region_min", dim::length, {});
      g.box_max = t.vector("region_max", dim::length, {});
      if (!(g.box_max.x > g.box_min.x && g.box_max.y > g.box_min.y && g.box_max.z > g.box_min.z))
        t.fail("region_max", "must exceed region_min in x, y and z");
      for (const ParticleGroup& other : out.groups)
        if (other.start == GroupStart::box && g.box_min.x < other.box_max.x && other.box_min.x < g.box_max.x &&
            g.box_min.y < other.box_max.y && other.box_min.y < g.box_max.y && g.box_min.z < other.box_max.z &&
            other.box_min.z < g.box_max.z)
          t.fail("region_min", "this group's box overlaps group " + in_quotes(other.name) + "'s");
      // Its own lattice, for its own beads (filling by size class).
      const double d = g.largest(m.diameter);
      g.box_spacing = t.quantity("spacing", dim::length, 1.1 * d, positive());
      if (g.box_spacing < d) t.fail("spacing", "must be at least the group's largest bead, or beads start overlapping");
      g.box_jitter = t.quantity("jitter", dim::length, default_jitter(g.box_spacing, d, fcc), non_negative());
      if (2 * g.box_jitter * approach_factor(fcc) > g.box_spacing - d)
        t.fail("jitter", std::string("must be below (spacing − the group's largest diameter)/") +
                             (fcc ? "(2√2) on an fcc lattice" : "2") + ", or beads may overlap");
    } else {
      for (const char* key : {"region_min", "region_max", "spacing", "jitter"})
        if (t.has(key))
          t.fail(key, "is a key of start = \"box\" (the groups in the bed share [placement]'s lattice)");
    }
    if (const int a = layer_axis(g.start); a >= 0) {
      if (axis >= 0 && axis != a)
        t.fail("start", "the layered groups must share one axis: bottom/top, low_x/high_x or low_z/high_z");
      axis = a;
    }
    g.initial_velocity = t.vector("initial_velocity", dim::velocity, {});
    t.accept("size");
    t.finish();
    const double lo = g.smallest(m.diameter), hi = g.largest(m.diameter);
    out.smallest = k == 0 ? lo : std::min(out.smallest, lo);
    out.largest = std::max(out.largest, hi);
    if (g.start != GroupStart::box) out.largest_in_bed = std::max(out.largest_in_bed, hi);
    out.count += g.count;
    volume_sum += static_cast<double>(g.count) * m.diameter * m.diameter * m.diameter;
    table.materials.push_back(m);
    out.groups.push_back(std::move(g));
  }
  if (fractions > 0 && fractions != static_cast<int>(tables.size()))
    root.fail("particles", "give every group a mass_fraction, or none (the fractions share placement.total_mass)");
  if (fractions > 0 && std::abs(fraction_sum - 1) > 1e-6) {
    std::ostringstream why;
    why << "the groups' mass_fraction values sum to " << fraction_sum << ", not 1";
    root.fail("particles", why.str());
  }
  if (total_mass && fractions == 0)
    root.subtable("placement")->fail("total_mass", "is shared by the groups' mass_fraction; no group gives one");
  if (out.count > 50'000'000) root.fail("particles", "the groups hold more than 5·10⁷ beads together");
  if (table.materials.size() > 64) root.fail("particles", "more than 64 groups");
  out.volume_mean = std::cbrt(volume_sum / static_cast<double>(out.count));
  if (out.largest_in_bed == 0) out.largest_in_bed = out.largest;  // every group in a box
  return out;
}

void read_placement(CaseTable& root, ParticleSpec& p, Vec3 domain_lo, Vec3 domain_hi, double largest) {
  std::optional<CaseTable> t = root.subtable("placement");
  p.region_min = t ? t->vector("region_min", dim::length, domain_lo) : domain_lo;
  p.region_max = t ? t->vector("region_max", dim::length, domain_hi) : domain_hi;
  p.spacing = 1.1 * largest;
  p.jitter = default_jitter(p.spacing, largest, false);
  if (!t) return;
  if (!(p.region_max.x > p.region_min.x && p.region_max.y > p.region_min.y && p.region_max.z > p.region_min.z))
    t->fail("region_max", "must exceed region_min in x, y and z");
  p.fcc = t->choice("lattice", "cubic", {"cubic", "fcc"}) == "fcc";
  p.spacing = t->quantity("spacing", dim::length, p.spacing, positive());
  if (p.spacing < largest) t->fail("spacing", "must be at least the largest bead's diameter, or beads start overlapping");
  // By default 0.05·d, or less where the spacing leaves less room.
  p.jitter = t->quantity("jitter", dim::length, default_jitter(p.spacing, largest, p.fcc), non_negative());
  if (2 * p.jitter * approach_factor(p.fcc) > p.spacing - largest)
    t->fail("jitter", std::string("must be below (spacing − largest diameter)/") +
                          (p.fcc ? "(2√2) on an fcc lattice" : "2") + ", or beads may overlap");
  p.seed = static_cast<std::uint64_t>(t->integer("seed", 1, 0, 1LL << 62));
  t->accept("total_mass");  // read with the groups
  t->finish();
}

}  // namespace blendem
