#include "blendem/fill/placement.hpp"

#include <stdexcept>

#include "blendem/fill/free_space.hpp"
#include "blendem/fill/lattice.hpp"
#include "blendem/particles/spawn.hpp"

namespace blendem {

State place_particles(const Model& model, const ParticleSpec& spec) {
  const double radius = 0.5 * model.materials.materials.at(0).diameter;
  const double clearance = radius + spec.jitter;
  LatticeSpec lattice{spec.region_min, spec.region_max, spec.spacing, spec.jitter, 0, spec.seed, spec.fcc};
  std::vector<Vec3> sites = free_positions(model, lattice_positions(lattice), clearance);
  if (sites.size() < spec.count)
    throw std::runtime_error("only " + std::to_string(sites.size()) + " of " + std::to_string(spec.count) +
                             " particles fit in the placement region; enlarge particles.region_min/max "
                             "or reduce particles.spacing");
  sites.resize(spec.count);
  State state;
  add_particles(state.particles, model.materials, 0, sites);
  for (Vec3& v : state.particles.velocity) v = spec.initial_velocity;
  return state;
}

}  // namespace blendem
