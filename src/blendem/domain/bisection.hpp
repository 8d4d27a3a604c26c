#pragma once
// The sub-domains of one case across ranks (issue 29): recursive coordinate
// bisection on bead counts, not volumes (a mixer's bed lies in the bottom of
// its trough, and equal volumes would leave most ranks idle). The domain's
// box is cut across its longest side at the coordinate that splits its beads
// in proportion to the ranks on either side (⌊P/2⌋ : ⌈P/2⌉), and each half is
// cut again, until every rank has a box. The boxes tile the domain: each
// point of it lies in exactly one (a cut belongs to its upper side).
//
// What a rank then sees of the others: its ghosts, the beads owned elsewhere
// within `halo` (the interaction range plus the skin) of its box. Host code,
// run at the re-sorts; the kernels never see it.
#include <cstdint>
#include <span>
#include <vector>

#include "blendem/core/vec3.hpp"

namespace blendem {

struct Box {
  Vec3 lo, hi;  // m; a point p is inside when lo ≤ p < hi on every axis
};

struct Decomposition {
  // The cut tree: node 0 is the root; a leaf names its rank.
  struct Node {
    std::uint8_t axis = 0;        // 0, 1, 2: x, y, z (leaves: unused)
    double cut = 0;               // m: below it the lower child, from it on the upper
    std::int32_t lower = -1, upper = -1;  // child nodes, −1 at a leaf
    std::int32_t rank = -1;       // at a leaf, its rank
  };
  std::vector<Node> nodes;
  std::vector<Box> boxes;  // per rank
  Box domain;
  unsigned ranks() const { return static_cast<unsigned>(boxes.size()); }
};

// Cuts `domain` into `ranks` boxes of nearly equal counts of `positions` (each
// inside the domain). Beads at one coordinate stay on one side of a cut, so
// ties may unbalance a cut by their number. Throws std::invalid_argument when
// ranks is 0 or more than the beads: a rank with no bead has nothing to do.
Decomposition bisect(std::span<const Vec3> positions, const Box& domain, unsigned ranks);

// The rank whose box holds `r` (a point outside the domain goes to the nearest
// box along the cuts).
unsigned owner_of(const Decomposition& d, Vec3 r);

// The distance from `r` to box `b` (0 inside), m.
double distance_to(const Box& b, Vec3 r);

// For each rank, the beads it sees as ghosts: owned by another rank, within
// `halo` of its box. `owner[i]` is bead i's rank (owner_of). Rank by rank,
// beads in index order.
std::vector<std::vector<std::uint32_t>> ghosts_of(const Decomposition& d, std::span<const Vec3> positions,
                                                  std::span<const std::uint32_t> owner, double halo);

// The largest count over the mean (1: balanced), for the rebalancing test.
double imbalance(std::span<const std::size_t> counts);

}  // namespace blendem
