#include "blendem/fill/placement.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include "blendem/fill/free_space.hpp"
#include "blendem/fill/lattice.hpp"
#include "blendem/particles/spawn.hpp"

namespace blendem {

std::vector<double> bead_diameters(const ParticleSpec& spec) {
  if (!spec.sized || spec.size.kind == SizeKind::fixed) return {};
  return sample_diameters(spec.size, spec.count, spec.seed);
}

namespace {

// Group k's own seed (its diameters, its box's jitter), from the spec's.
std::uint64_t group_seed(const ParticleSpec& spec, std::size_t k) { return spec.seed + 0x9e3779b97f4a7c15ULL * (k + 1); }

bool from_low_end(GroupStart s) {
  return s == GroupStart::bottom || s == GroupStart::low_x || s == GroupStart::low_z;
}
// The coordinate a layered group's sites are ranked by.
double layer_key(int axis, Vec3 r, Vec3 down) { return axis == 1 ? r.x : axis == 2 ? r.z : -dot(r, down); }

std::string group_label(const ParticleGroup& g, std::size_t k) {
  return g.name.empty() ? "group " + std::to_string(k + 1) : "group '" + g.name + "'";
}

// Whether a bead of radius r at c lies wholly inside the box.
bool inside(Vec3 c, double r, Vec3 lo, Vec3 hi) {
  return c.x - r >= lo.x && c.y - r >= lo.y && c.z - r >= lo.z && c.x + r <= hi.x && c.y + r <= hi.y &&
         c.z + r <= hi.z;
}
bool touches(Vec3 c, double r, Vec3 lo, Vec3 hi) {
  return c.x + r > lo.x && c.y + r > lo.y && c.z + r > lo.z && c.x - r < hi.x && c.y - r < hi.y && c.z - r < hi.z;
}

// The groups' beads. A box group fills its box on a lattice of its own (its
// spacing, for its own largest bead: filling by size class), lowest sites
// first, each bead wholly inside the box. The others share the lowest free
// sites of the common lattice, away from every box: the random groups draw
// theirs at random, the layered ones split what is left along their axis,
// from its two ends in the order the groups are given.
State place_groups(const Model& model, const ParticleSpec& spec) {
  const std::size_t groups = spec.groups.size();
  std::vector<std::vector<double>> diameters(groups);
  double radius = 0;  // the largest bead of the groups on the common lattice
  std::size_t bed_count = 0;
  int axis = -1;  // the layered groups' one axis
  std::vector<std::vector<Vec3>> boxed(groups);
  for (std::size_t k = 0; k < groups; ++k) {
    const ParticleGroup& g = spec.groups[k];
    diameters[k] = group_diameters(spec, k);
    const double r_max = 0.5 * g.largest(model.materials.materials.at(g.type).diameter);
    if (g.start == GroupStart::box) {
      const double jitter = g.box_jitter >= 0 ? g.box_jitter : spec.jitter;
      const LatticeSpec own{g.box_min, g.box_max, g.box_spacing > 0 ? g.box_spacing : 2.2 * r_max, jitter, 0,
                            group_seed(spec, k), spec.fcc};
      for_each_lattice_site(own, [&](Vec3 r) {
        if (inside(r, r_max + jitter, g.box_min, g.box_max) && is_free(model, r, r_max + jitter))
          boxed[k].push_back(r);
        return boxed[k].size() < g.count;
      });
      if (boxed[k].size() < g.count)
        throw std::runtime_error("only " + std::to_string(boxed[k].size()) + " of the " + std::to_string(g.count) +
                                 " beads of " + group_label(g, k) +
                                 " fit in its box; enlarge its region_min/max or reduce its spacing");
      continue;
    }
    radius = std::max(radius, r_max);
    bed_count += g.count;
    if (const int a = layer_axis(g.start); a >= 0) {
      if (axis >= 0 && axis != a) throw std::invalid_argument("the groups' layers must all lie along one axis");
      axis = a;
    }
  }
  const LatticeSpec lattice{spec.region_min, spec.region_max, spec.spacing, spec.jitter, 0, spec.seed, spec.fcc};
  // The bed's sites, lowest first, clear of the boxes.
  std::vector<Vec3> bed;
  if (bed_count > 0) {
    for_each_lattice_site(lattice, [&](Vec3 r) {
      bool clear = true;
      for (std::size_t k = 0; k < groups && clear; ++k)
        if (spec.groups[k].start == GroupStart::box)
          clear = !touches(r, radius + spec.jitter, spec.groups[k].box_min, spec.groups[k].box_max);
      if (clear && is_free(model, r, radius + spec.jitter)) bed.push_back(r);
      return bed.size() < bed_count;
    });
    if (bed.size() < bed_count)
      throw std::runtime_error("only " + std::to_string(bed.size()) + " of " + std::to_string(bed_count) +
                               " particles fit in the placement region; enlarge placement.region_min/max "
                               "or reduce placement.spacing");
  }
  std::vector<std::size_t> order(bed.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(spec.seed ^ 0x6a09e667f3bcc908ULL);  // not the jitter's stream
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
  std::vector<std::vector<std::size_t>> picked(groups);  // bed positions of each group
  std::size_t next = 0;
  for (std::size_t k = 0; k < groups; ++k)
    if (spec.groups[k].start == GroupStart::random)
      for (std::size_t i = 0; i < spec.groups[k].count; ++i) picked[k].push_back(order[next++]);
  // What the random groups left, ranked along the layers' axis (ties in lattice order).
  std::vector<std::size_t> rest(order.begin() + static_cast<std::ptrdiff_t>(next), order.end());
  const double g_norm = norm(model.gravity);
  const Vec3 down = g_norm > 0 ? (1.0 / g_norm) * model.gravity : Vec3{0, -1, 0};
  std::sort(rest.begin(), rest.end(), [&](std::size_t a, std::size_t b) {
    const double ka = layer_key(axis, bed[a], down), kb = layer_key(axis, bed[b], down);
    return ka != kb ? ka < kb : a < b;
  });
  std::size_t low = 0, high = rest.size();
  for (std::size_t k = 0; k < groups; ++k) {
    const ParticleGroup& g = spec.groups[k];
    if (layer_axis(g.start) < 0) continue;
    for (std::size_t i = 0; i < g.count; ++i) picked[k].push_back(from_low_end(g.start) ? rest[low++] : rest[--high]);
  }
  State state;
  ParticleStore& p = state.particles;
  for (std::size_t k = 0; k < groups; ++k) {
    const ParticleGroup& g = spec.groups[k];
    std::vector<Vec3> sites;
    if (g.start == GroupStart::box) {
      sites = std::move(boxed[k]);
    } else {
      std::sort(picked[k].begin(), picked[k].end());  // in lattice order, for locality
      for (std::size_t i : picked[k]) sites.push_back(bed[i]);
    }
    const std::size_t first = p.size();
    add_particles(p, model.materials, g.type, sites, diameters[k]);
    for (std::size_t i = first; i < p.size(); ++i) p.velocity[i] = g.initial_velocity;
  }
  return state;
}

}  // namespace

std::vector<double> group_diameters(const ParticleSpec& spec, std::size_t group) {
  const ParticleGroup& g = spec.groups.at(group);
  if (!g.sized || g.size.kind == SizeKind::fixed) return {};
  return sample_diameters(g.size, g.count, group_seed(spec, group));
}

State place_particles(const Model& model, const ParticleSpec& spec) {
  if (!spec.groups.empty()) return place_groups(model, spec);
  const double radius = 0.5 * model.materials.materials.at(0).diameter;
  const std::vector<double> diameters = bead_diameters(spec);
  LatticeSpec lattice{spec.region_min, spec.region_max, spec.spacing, spec.jitter, 0, spec.seed, spec.fcc};
  const std::uint64_t lattice_sites = lattice_site_count(lattice);
  if (lattice_sites > kMaxLatticeSites)
    throw std::runtime_error("the placement region holds " + std::to_string(lattice_sites) +
                             " lattice sites at this spacing; at most " + std::to_string(kMaxLatticeSites) +
                             " are searched: give particles.region_min/max about the bed");
  // The sites are visited in the lattice's order and kept when free, up to the
  // count: no more of the lattice is built than the beds it yields.
  std::vector<Vec3> sites;
  sites.reserve(spec.count);
  for_each_lattice_site(lattice, [&](Vec3 r) {
    const double r_next = diameters.empty() ? radius : 0.5 * diameters[sites.size()];
    if (is_free(model, r, r_next + spec.jitter)) sites.push_back(r);
    return sites.size() < spec.count;
  });
  if (sites.size() < spec.count)
    throw std::runtime_error("only " + std::to_string(sites.size()) + " of " + std::to_string(spec.count) +
                             " particles fit in the placement region; enlarge particles.region_min/max "
                             "or reduce particles.spacing");
  State state;
  add_particles(state.particles, model.materials, 0, sites, diameters);
  for (Vec3& v : state.particles.velocity) v = spec.initial_velocity;
  return state;
}

}  // namespace blendem
