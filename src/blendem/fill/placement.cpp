#include "blendem/fill/placement.hpp"

#include <stdexcept>

#include "blendem/fill/free_space.hpp"
#include "blendem/fill/lattice.hpp"
#include "blendem/particles/spawn.hpp"

namespace blendem {

std::vector<double> bead_diameters(const ParticleSpec& spec) {
  if (!spec.sized || spec.size.kind == SizeKind::fixed) return {};
  return sample_diameters(spec.size, spec.count, spec.seed);
}

State place_particles(const Model& model, const ParticleSpec& spec) {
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
