#include "blendem/particles/particle_store.hpp"

namespace blendem {

void ParticleStore::resize(std::size_t n) {
  id.resize(n);
  type.resize(n);
  radius.resize(n);
  inv_mass.resize(n);
  inv_inertia.resize(n);
  position.resize(n);
  velocity.resize(n);
  angular_velocity.resize(n);
  force.resize(n);
  torque.resize(n);
  wall_slots.resize(n);
}

namespace {
template <class T>
void permute(std::vector<T>& values, std::span<const std::uint32_t> order, std::size_t stride = 1) {
  std::vector<T> out(values.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(order.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < stride; ++k) out[i * stride + k] = values[order[i] * stride + k];
  values.swap(out);
}
template <class T>
std::size_t capacity_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

void ParticleStore::apply_permutation(std::span<const std::uint32_t> order) {
  permute(id, order);
  permute(type, order);
  permute(radius, order);
  permute(inv_mass, order);
  permute(inv_inertia, order);
  permute(position, order);
  permute(velocity, order);
  permute(angular_velocity, order);
  permute(force, order);
  permute(torque, order);
  permute(wall_slots, order);
}

std::size_t ParticleStore::bytes() const {
  return capacity_bytes(id) + capacity_bytes(type) + capacity_bytes(radius) + capacity_bytes(inv_mass) +
         capacity_bytes(inv_inertia) + capacity_bytes(position) + capacity_bytes(velocity) +
         capacity_bytes(angular_velocity) + capacity_bytes(force) + capacity_bytes(torque) +
         capacity_bytes(wall_slots);
}

}  // namespace blendem
