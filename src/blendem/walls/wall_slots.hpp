#pragma once
// The wall springs of one particle: a few slots, each tagged with the wall
// shape its contact belongs to, so that a bead in a corner keeps one history
// a wall it touches. The particle store holds them (ParticleStore::wall_pool).
#include <cstddef>
#include <cstdint>

#include "blendem/core/host_device.hpp"
#include "blendem/core/vec3.hpp"

namespace blendem {

// A particle touches at most a handful of wall shapes at once (a corner has three).
inline constexpr int kWallSlots = 4;
inline constexpr std::int16_t kNoShape = -1;
inline constexpr std::size_t kMaxWallShapes = 32767;  // what a slot's tag holds

// One particle's slots: the tags packed apart from the springs (104 bytes, not
// the 128 of four tagged springs each padded to 32).
struct WallSlots {
  std::int16_t shape[kWallSlots] = {kNoShape, kNoShape, kNoShape, kNoShape};  // global shape index, or kNoShape
  Vec3 spring[kWallSlots];                                                    // m, tangential displacement
  BLENDEM_HD bool empty() const {
    for (std::int16_t s : shape)
      if (s != kNoShape) return false;
    return true;
  }
};

// With the EPSD rolling resistance, the rolling springs of one particle's
// slots (N·m), slot for slot, kept apart (ParticleStore::wall_rolling) so
// that the other laws' slots stay as small as they are.
struct WallRolling {
  Vec3 spring[kWallSlots];
};

// The slot of `shape` among a particle's wall slots, or a free slot claimed
// for it (its springs zeroed, the rolling one too where `rolling` is given);
// −1 when all are taken.
BLENDEM_HD inline int wall_slot_for(WallSlots& slots, std::int16_t shape, WallRolling* rolling = nullptr) {
  int free_slot = -1;
  for (int s = 0; s < kWallSlots; ++s) {
    if (slots.shape[s] == shape) return s;
    if (slots.shape[s] == kNoShape && free_slot < 0) free_slot = s;
  }
  if (free_slot < 0) return -1;
  slots.shape[free_slot] = shape;
  slots.spring[free_slot] = Vec3{};
  if (rolling) rolling->spring[free_slot] = Vec3{};
  return free_slot;
}

// Frees the slot of `shape`, if the particle holds one.
BLENDEM_HD inline void release_wall_slot(WallSlots& slots, std::int16_t shape) {
  for (int s = 0; s < kWallSlots; ++s)
    if (slots.shape[s] == shape) {
      slots.shape[s] = kNoShape;
      slots.spring[s] = Vec3{};
    }
}

}  // namespace blendem
