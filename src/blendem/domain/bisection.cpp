#include "blendem/domain/bisection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace blendem {
namespace {

double component(Vec3 v, unsigned axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }
void set_component(Vec3& v, unsigned axis, double value) { (axis == 0 ? v.x : axis == 1 ? v.y : v.z) = value; }

struct Cutter {
  std::span<const Vec3> positions;
  Decomposition& d;

  // Cuts `box` holding the beads `ids` for ranks first .. first + count − 1; returns the node.
  std::int32_t cut(const Box& box, std::span<std::uint32_t> ids, unsigned first, unsigned count) {
    const std::int32_t node = static_cast<std::int32_t>(d.nodes.size());
    d.nodes.emplace_back();
    if (count == 1) {
      d.nodes[node].rank = static_cast<std::int32_t>(first);
      d.boxes[first] = box;
      return node;
    }
    const Vec3 size = box.hi - box.lo;
    const unsigned lower_ranks = count / 2;
    // The lower side takes its ranks' share of the beads, k of them. Beads at
    // one coordinate cannot be parted, so the cut goes at the k-th smallest
    // coordinate (those at it go up) or just above it (they go down),
    // whichever comes nearer k, each side keeping a bead for each of its
    // ranks; the longest side first, then the others.
    const std::size_t n = ids.size(), k = n * lower_ranks / count;
    unsigned axes[3] = {0, 1, 2};
    std::stable_sort(axes, axes + 3,
                     [&](unsigned a, unsigned b) { return component(size, a) > component(size, b); });
    for (const unsigned axis : axes) {
      std::nth_element(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(k), ids.end(),
                       [&](std::uint32_t a, std::uint32_t b) {
                         return component(positions[a], axis) < component(positions[b], axis);
                       });
      const double at = component(positions[ids[k]], axis);
      std::size_t below_at = 0, up_to_at = 0;
      double next = INFINITY;
      for (const std::uint32_t i : ids) {
        const double c = component(positions[i], axis);
        below_at += c < at;
        up_to_at += c <= at;
        if (c > at) next = std::min(next, c);
      }
      auto fits = [&](std::size_t below) { return below >= lower_ranks && n - below >= count - lower_ranks; };
      const bool take_at = fits(below_at), take_next = std::isfinite(next) && fits(up_to_at);
      if (!take_at && !take_next) continue;
      const bool above = take_next && (!take_at || up_to_at - k < k - below_at);
      const double cut_at = above ? next : at;
      const auto split = std::partition(ids.begin(), ids.end(),
                                        [&](std::uint32_t i) { return component(positions[i], axis) < cut_at; });
      const std::size_t below = static_cast<std::size_t>(split - ids.begin());
      Box lower = box, upper = box;
      set_component(lower.hi, axis, cut_at);
      set_component(upper.lo, axis, cut_at);
      d.nodes[node].axis = static_cast<std::uint8_t>(axis);
      d.nodes[node].cut = cut_at;
      const std::int32_t lo_node = cut(lower, ids.first(below), first, lower_ranks);
      const std::int32_t hi_node = cut(upper, ids.subspan(below), first + lower_ranks, count - lower_ranks);
      d.nodes[node].lower = lo_node, d.nodes[node].upper = hi_node;
      return node;
    }
    throw std::invalid_argument("the beads cannot be cut into " + std::to_string(count) +
                                " ranks: too many of them share their coordinates");
  }
};

}  // namespace

Decomposition bisect(std::span<const Vec3> positions, const Box& domain, unsigned ranks) {
  if (ranks == 0) throw std::invalid_argument("a decomposition needs at least one rank");
  if (ranks > positions.size())
    throw std::invalid_argument(std::to_string(ranks) + " ranks for " + std::to_string(positions.size()) +
                                " beads: more ranks than the domain can be cut into (a rank would hold none)");
  Decomposition d;
  d.domain = domain;
  d.boxes.resize(ranks);
  std::vector<std::uint32_t> ids(positions.size());
  std::iota(ids.begin(), ids.end(), 0u);
  Cutter{positions, d}.cut(domain, ids, 0, ranks);
  return d;
}

unsigned owner_of(const Decomposition& d, Vec3 r) {
  std::int32_t node = 0;
  while (d.nodes[node].rank < 0) {
    const Decomposition::Node& n = d.nodes[node];
    node = component(r, n.axis) < n.cut ? n.lower : n.upper;
  }
  return static_cast<unsigned>(d.nodes[node].rank);
}

double distance_to(const Box& b, Vec3 r) {
  auto gap = [](double v, double lo, double hi) { return v < lo ? lo - v : v > hi ? v - hi : 0.0; };
  const double gx = gap(r.x, b.lo.x, b.hi.x), gy = gap(r.y, b.lo.y, b.hi.y), gz = gap(r.z, b.lo.z, b.hi.z);
  return std::sqrt(gx * gx + gy * gy + gz * gz);
}

std::vector<std::vector<std::uint32_t>> ghosts_of(const Decomposition& d, std::span<const Vec3> positions,
                                                  std::span<const std::uint32_t> owner, double halo) {
  std::vector<std::vector<std::uint32_t>> out(d.ranks());
  // Down the cut tree to the boxes a halo round the bead may reach (a side of
  // a cut is skipped when the bead is farther than the halo from the cut),
  // each then tested exactly: a few boxes a bead, not every rank's.
  std::vector<std::int32_t> stack;
  std::vector<unsigned> near;
  for (std::uint32_t i = 0; i < positions.size(); ++i) {
    const Vec3 r = positions[i];
    near.clear();
    stack.assign(1, 0);
    while (!stack.empty()) {
      const Decomposition::Node& n = d.nodes[stack.back()];
      stack.pop_back();
      if (n.rank >= 0) {
        near.push_back(static_cast<unsigned>(n.rank));
        continue;
      }
      // The gaps as distance_to takes them: never a box it would count skipped.
      const double c = component(r, n.axis);
      if (c - n.cut <= halo) stack.push_back(n.lower);
      if (n.cut - c <= halo) stack.push_back(n.upper);
    }
    std::sort(near.begin(), near.end());
    for (const unsigned k : near)
      if (k != owner[i] && distance_to(d.boxes[k], r) <= halo) out[k].push_back(i);
  }
  return out;
}

double imbalance(std::span<const std::size_t> counts) {
  if (counts.empty()) return 1;
  const double total = static_cast<double>(std::accumulate(counts.begin(), counts.end(), std::size_t{0}));
  const double most = static_cast<double>(*std::max_element(counts.begin(), counts.end()));
  return total > 0 ? most * static_cast<double>(counts.size()) / total : 1;
}

}  // namespace blendem
