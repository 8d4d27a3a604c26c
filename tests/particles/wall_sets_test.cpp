// Wall slots live in a pool, one set for each bead that may touch a wall: a
// bead's slots must follow it through re-sorts and compactions unchanged, and
// a compaction must drop exactly the sets whose slots are all free.
#include <gtest/gtest.h>

#include <cstring>
#include <numeric>

#include "blendem/particles/particle_store.hpp"

namespace blendem {
namespace {

WallSlots slots_for(std::uint32_t id) {
  WallSlots s;
  s.shape[id % kWallSlots] = static_cast<std::int16_t>(id);
  s.spring[id % kWallSlots] = {1e-6 * id, -2e-6 * id, 3e-6};
  return s;
}

bool same(const WallSlots& a, const WallSlots& b) {
  return std::memcmp(a.shape, b.shape, sizeof a.shape) == 0 && std::memcmp(a.spring, b.spring, sizeof a.spring) == 0;
}

TEST(WallSets, SlotsFollowTheirBeadThroughResortsAndCompactions) {
  ParticleStore p;
  p.resize(12);
  std::iota(p.id.begin(), p.id.end(), 0u);
  // Beads 0, 3, 6, 9 hold a contact; 1 and 4 hold a set whose slots are free.
  for (std::uint32_t i = 0; i < 12; i += 3) p.set_wall_slots(i, slots_for(i));
  p.set_wall_slots(1, WallSlots{});  // no set: nothing taken
  EXPECT_EQ(p.wall_set[1], kNoWallSet);
  p.set_wall_slots(4, slots_for(4));
  p.set_wall_slots(7, slots_for(7));
  p.set_wall_slots(4, WallSlots{});  // freed again: its set stays until compacted
  ASSERT_EQ(p.wall_pool.size(), 6u);

  const std::vector<std::uint32_t> order{11, 4, 7, 0, 2, 9, 1, 3, 10, 6, 5, 8};
  p.apply_permutation(order);
  p.compact_wall_sets();
  EXPECT_EQ(p.wall_pool.size(), 5u);  // beads 0, 3, 6, 7, 9
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::uint32_t id = p.id[i];
    const bool holds = id % 3 == 0 || id == 7;
    EXPECT_TRUE(same(p.wall_slots_of(i), holds ? slots_for(id) : WallSlots{})) << "bead " << id;
    EXPECT_EQ(p.wall_set[i] != kNoWallSet, holds) << "bead " << id;
  }
}

}  // namespace
}  // namespace blendem
