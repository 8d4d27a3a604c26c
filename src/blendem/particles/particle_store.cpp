#include "blendem/particles/particle_store.hpp"

#include <stdexcept>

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

void ParticleStore::set_wall_slots(std::size_t i, const WallSlots& slots, const WallRolling& rolling) {
  if (wall_set[i] == kNoWallSet) {
    if (slots.empty()) return;
    wall_set[i] = static_cast<std::uint32_t>(wall_pool.size());
    grow_wall_pool(wall_pool.size() + 1);
  }
  wall_pool[wall_set[i]] = slots;
  if (rolling_history) wall_rolling[wall_set[i]] = rolling;
}

void ParticleStore::grow_wall_pool(std::size_t sets) {
  wall_pool.resize(sets);
  if (rolling_history) wall_rolling.resize(sets);
}

void ParticleStore::compact_wall_sets() {
  wall_pool_spare.clear();
  wall_rolling_spare.clear();
  for (std::size_t i = 0; i < wall_set.size(); ++i) {
    if (wall_set[i] == kNoWallSet) continue;
    if (wall_pool[wall_set[i]].empty()) {
      wall_set[i] = kNoWallSet;
      continue;
    }
    wall_pool_spare.push_back(wall_pool[wall_set[i]]);
    if (rolling_history) wall_rolling_spare.push_back(wall_rolling[wall_set[i]]);
    wall_set[i] = static_cast<std::uint32_t>(wall_pool_spare.size() - 1);
  }
  wall_pool.swap(wall_pool_spare);
  wall_rolling.swap(wall_rolling_spare);
}

namespace {
// New index i takes what old index order[i] held, moved cycle by cycle in
// place: a second array would cost more than the moves, since fresh memory is
// faulted in page by page (24 ms for the 9.6 MB of a 400 000-bead Vec3 array
// on the project's VM, against 1.5 ms of copying).
template <class T>
void permute(std::vector<T>& values, std::span<const std::uint32_t> order, std::vector<bool>& placed) {
  if (order.size() != values.size()) throw std::invalid_argument("apply_permutation: the order has the wrong size");
  placed.assign(order.size(), false);
  for (std::size_t start = 0; start < order.size(); ++start) {
    if (placed[start]) continue;
    const T carried = values[start];
    std::size_t i = start;
    for (;;) {
      placed[i] = true;
      const std::size_t from = order[i];
      if (from == start) {
        values[i] = carried;
        break;
      }
      // Not a permutation: the walk would never close its cycle.
      if (from >= order.size() || placed[from]) throw std::invalid_argument("apply_permutation: not a permutation");
      values[i] = values[from];
      i = from;
    }
  }
}
template <class T>
std::size_t capacity_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

void ParticleStore::apply_permutation(std::span<const std::uint32_t> order) {
  std::vector<bool> placed;
  permute(id, order, placed);
  permute(type, order, placed);
  permute(radius, order, placed);
  permute(inv_mass, order, placed);
  permute(inv_inertia, order, placed);
  permute(position, order, placed);
  permute(velocity, order, placed);
  permute(angular_velocity, order, placed);
  permute(force, order, placed);
  permute(torque, order, placed);
  permute(wall_set, order, placed);  // the sets stay where they are in the pool
}

std::size_t ParticleStore::bytes() const {
  return capacity_bytes(id) + capacity_bytes(type) + capacity_bytes(radius) + capacity_bytes(inv_mass) +
         capacity_bytes(inv_inertia) + capacity_bytes(position) + capacity_bytes(velocity) +
         capacity_bytes(angular_velocity) + capacity_bytes(force) + capacity_bytes(torque) + capacity_bytes(wall_set) +
         capacity_bytes(wall_pool) + capacity_bytes(wall_pool_spare) +
         capacity_bytes(wall_rolling) + capacity_bytes(wall_rolling_spare);
}

}  // namespace blendem
