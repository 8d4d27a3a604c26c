#pragma once
// The particles, one contiguous array per property (structure of arrays).
//
// Array indices change when the particles are re-sorted for locality; `id` does
// not. Outputs and checkpoints refer to particles by id; the neighbor list's
// springs follow a re-sort through its map of old indices (rebuild_and_resort.cpp).
// Every array is permuted together by `apply_permutation`.
#include <cstdint>
#include <span>
#include <vector>

#include "blendem/core/vec3.hpp"
#include "blendem/walls/wall_slots.hpp"

namespace blendem {

inline constexpr std::uint32_t kNoWallSet = 0xFFFFFFFFu;  // a bead whose slots are all free

struct ParticleStore {
  std::vector<std::uint32_t> id;      // stable identity, 0..N-1
  std::vector<std::uint16_t> type;    // index into the material table
  std::vector<double> radius;         // m
  std::vector<double> inv_mass;       // 1/kg
  std::vector<double> inv_inertia;    // 1/(kg·m²)
  std::vector<Vec3> position;         // m, world frame
  std::vector<Vec3> velocity;         // m/s
  std::vector<Vec3> angular_velocity; // rad/s
  std::vector<Vec3> force;            // N, of the last force evaluation
  std::vector<Vec3> torque;           // N·m, of the last force evaluation
  // Wall slots only for the beads that may touch a wall (the step gives a set
  // to each bead it tests against a body; at each rebuild the free ones are
  // dropped): bead i's are wall_pool[wall_set[i]], or all free (kNoWallSet).
  std::vector<std::uint32_t> wall_set;
  std::vector<WallSlots> wall_pool;
  std::vector<WallSlots> wall_pool_spare;  // compact_wall_sets' second buffer, kept for reuse
  // With the EPSD rolling resistance (rolling_history): each set's rolling
  // springs, wall_rolling[wall_set[i]] beside wall_pool[wall_set[i]].
  bool rolling_history = false;
  std::vector<WallRolling> wall_rolling;
  std::vector<WallRolling> wall_rolling_spare;
  // Split across ranks (domain/, parallel/): the last `ghosts` beads are
  // copies of beads that other ranks own, there only to be partners in this
  // rank's pairs. The step moves and the walls touch the others alone
  // (owned()); the list and the pair forces take them all. 0 in one process.
  std::size_t ghosts = 0;

  std::size_t size() const { return id.size(); }
  std::size_t owned() const { return id.size() - ghosts; }
  WallSlots wall_slots_of(std::size_t i) const {
    return wall_set[i] == kNoWallSet ? WallSlots{} : wall_pool[wall_set[i]];
  }
  WallRolling wall_rolling_of(std::size_t i) const {
    return wall_set[i] == kNoWallSet || !rolling_history ? WallRolling{} : wall_rolling[wall_set[i]];
  }
  // Sets bead i's slots (giving it a set when any is taken), and with a
  // rolling history their rolling springs.
  void set_wall_slots(std::size_t i, const WallSlots& slots, const WallRolling& rolling = {});
  // Grows the pool (and the rolling springs beside it) to `sets` sets.
  void grow_wall_pool(std::size_t sets);
  // Drops the sets whose slots are all free and packs the others in bead order.
  void compact_wall_sets();
  void resize(std::size_t n);
  // Reorders every array so that new index i holds what old index order[i] held;
  // `order` must be a permutation of 0 .. size() − 1 (std::invalid_argument otherwise).
  void apply_permutation(std::span<const std::uint32_t> order);
  // Bytes held by the arrays (capacity), for the memory figures of `bench`.
  std::size_t bytes() const;
};

}  // namespace blendem
