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
  wall_set.resize(n, kNoWallSet);
}

void ParticleStore::set_wall_slots(std::size_t i, const WallSlots& slots) {
  if (wall_set[i] == kNoWallSet) {
    if (slots.empty()) return;
    wall_set[i] = static_cast<std::uint32_t>(wall_pool.size());
    wall_pool.push_back(slots);
    return;
  }
  wall_pool[wall_set[i]] = slots;
}

void ParticleStore::compact_wall_sets() {
  wall_pool_spare.clear();
  for (std::size_t i = 0; i < wall_set.size(); ++i) {
    if (wall_set[i] == kNoWallSet) continue;
    if (wall_pool[wall_set[i]].empty()) {
      wall_set[i] = kNoWallSet;
      continue;
    }
    wall_pool_spare.push_back(wall_pool[wall_set[i]]);
    wall_set[i] = static_cast<std::uint32_t>(wall_pool_spare.size() - 1);
  }
  wall_pool.swap(wall_pool_spare);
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
  permute(wall_set, order);  // the sets stay where they are in the pool
}

std::size_t ParticleStore::bytes() const {
  return capacity_bytes(id) + capacity_bytes(type) + capacity_bytes(radius) + capacity_bytes(inv_mass) +
         capacity_bytes(inv_inertia) + capacity_bytes(position) + capacity_bytes(velocity) +
         capacity_bytes(angular_velocity) + capacity_bytes(force) + capacity_bytes(torque) +
         capacity_bytes(wall_set) + capacity_bytes(wall_pool) + capacity_bytes(wall_pool_spare);
}

}  // namespace blendem
