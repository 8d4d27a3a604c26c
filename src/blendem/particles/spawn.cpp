#include "blendem/particles/spawn.hpp"

namespace blendem {

std::size_t add_particle(ParticleStore& store, const MaterialTable& materials, unsigned type, Vec3 position,
                         Vec3 velocity, Vec3 angular_velocity) {
  const std::size_t i = store.size();
  add_particles(store, materials, type, std::span<const Vec3>(&position, 1));
  store.velocity[i] = velocity;
  store.angular_velocity[i] = angular_velocity;
  return i;
}

void add_particles(ParticleStore& store, const MaterialTable& materials, unsigned type,
                   std::span<const Vec3> positions) {
  add_particles(store, materials, type, positions, {});
}

void add_particles(ParticleStore& store, const MaterialTable& materials, unsigned type,
                   std::span<const Vec3> positions, std::span<const double> diameters) {
  Material m = materials.materials.at(type);
  const double own = m.diameter;
  const std::size_t first = store.size();
  store.resize(first + positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const std::size_t i = first + k;
    store.id[i] = static_cast<std::uint32_t>(i);
    store.type[i] = static_cast<std::uint16_t>(type);
    m.diameter = diameters.empty() ? own : diameters[k];
    store.radius[i] = 0.5 * m.diameter;
    store.inv_mass[i] = 1.0 / m.mass();
    store.inv_inertia[i] = 1.0 / m.inertia();
    store.position[i] = positions[k];
  }
}

}  // namespace blendem
