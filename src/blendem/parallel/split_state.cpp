#include "blendem/parallel/split_state.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "blendem/neighbor/list_layout.hpp"

namespace blendem {
namespace {

inline constexpr std::uint32_t kAbsent = 0xFFFFFFFFu;

}  // namespace

void lay_local_pairs(std::vector<LocalPair>& pairs, std::size_t n, unsigned width, NeighborList& list) {
  std::sort(pairs.begin(), pairs.end(),
            [](const LocalPair& a, const LocalPair& b) { return a.row != b.row ? a.row < b.row : a.partner < b.partner; });
  std::vector<std::uint32_t> offsets(n + 1, 0), partner(pairs.size());
  std::vector<Vec3> spring(pairs.size()), rolling;
  const bool with_rolling = width == kRollingHistory;
  if (with_rolling) rolling.resize(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    ++offsets[pairs[k].row + 1];
    partner[k] = pairs[k].partner;
    spring[k] = pairs[k].spring;
    if (with_rolling) rolling[k] = pairs[k].rolling;
  }
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  list = NeighborList{};
  list.history_width = width;
  set_rows(offsets, partner, spring, list, {}, rolling);
}

namespace {

// The pairs of `carry` (collected from a list of `n` beads), each with its two beads' indices.
template <class F>
void for_each_carried(const SpringCarry& carry, F f) {
  if (carry.offsets.empty()) return;
  const bool with_rolling = carry.rolling.size() == carry.spring.size();
  for (std::size_t i = 0; i + 1 < carry.offsets.size(); ++i)
    for (std::uint32_t p = carry.offsets[i]; p < carry.offsets[i + 1]; ++p)
      f(static_cast<std::uint32_t>(i), carry.partner[p], carry.spring[p], with_rolling ? carry.rolling[p] : Vec3{});
}

std::uint32_t largest_id(const std::vector<std::uint32_t>& ids) {
  return ids.empty() ? 0 : *std::max_element(ids.begin(), ids.end());
}

// The pairs in contact that this part counts for the whole: those it lists,
// its own (GhostPairs: of two owned beads, and of an owned bead and a ghost
// where the owned one is the pair's keeper; the ghost's owner counts the others),
// all in its owned beads' rows (a ghost comes after them). Counted from the
// list, so that a part just split (whose diagnostics are the whole's) counts
// its own.
std::uint64_t owned_contacts(const State& part) {
  const ParticleStore& p = part.particles;
  const NeighborList& list = part.neighbors;
  if (list.row_count() != p.size()) return part.diagnostics.contacts;
  std::uint64_t count = 0;
  for (std::size_t i = 0; i < p.owned(); ++i)
    for (std::uint32_t k = 0; k < list.row_length[i]; ++k) {
      const std::uint32_t j = list.neighbors[list.slot(i, k)];
      if (j == i) continue;  // padding
      const double reach = p.radius[i] + p.radius[j];
      if (norm2(p.position[j] - p.position[i]) >= reach * reach) continue;
      count += j < p.owned() || pair_keeper(p.id[i], p.id[j]) == p.id[i];  // a list laid by hand may hold others'
    }
  return count;
}

}  // namespace

void live_pairs(const State& part, SpringCarry& scratch, std::vector<PairRecord>& out) {
  const ParticleStore& p = part.particles;
  collect_springs(part.neighbors, scratch);
  out.clear();
  for_each_carried(scratch, [&](std::uint32_t li, std::uint32_t lj, Vec3 spring, Vec3 rolling) {
    out.push_back({p.id[li], p.id[lj], spring, rolling});
  });
}

BeadRecord bead_record(const ParticleStore& p, std::size_t l, bool with_walls) {
  BeadRecord b;
  b.id = p.id[l], b.type = p.type[l], b.radius = p.radius[l], b.inv_mass = p.inv_mass[l];
  b.inv_inertia = p.inv_inertia[l], b.position = p.position[l], b.velocity = p.velocity[l];
  b.angular_velocity = p.angular_velocity[l], b.force = p.force[l], b.torque = p.torque[l];
  if (with_walls) b.slots = p.wall_slots_of(l), b.rolling = p.wall_rolling_of(l);
  return b;
}

void put_bead(ParticleStore& p, std::size_t l, const BeadRecord& b) {
  p.id[l] = b.id, p.type[l] = b.type, p.radius[l] = b.radius, p.inv_mass[l] = b.inv_mass;
  p.inv_inertia[l] = b.inv_inertia, p.position[l] = b.position, p.velocity[l] = b.velocity;
  p.angular_velocity[l] = b.angular_velocity, p.force[l] = b.force, p.torque[l] = b.torque;
}

std::size_t migrants(const std::vector<PartRecords>& parts, const State& whole, const Decomposition& cut) {
  std::vector<std::uint32_t> was;  // by id, the rank that owned it
  for (std::uint32_t q = 0; q < parts.size(); ++q)
    for (const BeadRecord& b : parts[q].beads) {
      if (b.id >= was.size()) was.resize(b.id + 1, 0);
      was[b.id] = q;
    }
  std::size_t moved = 0;
  for (std::size_t i = 0; i < whole.particles.size(); ++i)
    moved += owner_of(cut, whole.particles.position[i]) != was[whole.particles.id[i]];
  return moved;
}

double halo_of(const Model& model, const ParticleStore& particles) {
  double largest = 0;
  for (double r : particles.radius) largest = std::max(largest, r);
  return 2 * largest + model.neighbor.skin;
}

Box split_domain(const Model& model, const ParticleStore& particles) {
  Box box{model.domain_min, model.domain_max};
  for (const Vec3& r : particles.position) {
    box.lo = {std::min(box.lo.x, r.x), std::min(box.lo.y, r.y), std::min(box.lo.z, r.z)};
    // The boxes are half-open: the top must lie above the highest bead.
    box.hi = {std::max(box.hi.x, std::nextafter(r.x, INFINITY)), std::max(box.hi.y, std::nextafter(r.y, INFINITY)),
              std::max(box.hi.z, std::nextafter(r.z, INFINITY))};
  }
  return box;
}

SplitState split_state(const Model& model, const State& whole, unsigned ranks) {
  return split_state(model, whole, bisect(whole.particles.position, split_domain(model, whole.particles), ranks));
}

SplitState split_state(const Model& model, const State& whole, const Decomposition& cut) {
  const ParticleStore& all = whole.particles;
  if (all.ghosts != 0) throw std::invalid_argument("split_state: the state is itself a rank's part");
  const std::size_t n = all.size();
  SplitState split;
  split.cut = cut;
  split.halo = halo_of(model, all);
  std::vector<std::uint32_t> owner(n);
  for (std::size_t i = 0; i < n; ++i) owner[i] = owner_of(cut, all.position[i]);
  const std::vector<std::vector<std::uint32_t>> ghosts = ghosts_of(cut, all.position, owner, split.halo);
  SpringCarry carry;
  collect_springs(whole.neighbors, carry);
  std::vector<std::uint32_t> local_of(n, kAbsent);
  split.ranks.resize(cut.ranks());
  for (unsigned r = 0; r < cut.ranks(); ++r) {
    std::vector<std::uint32_t> members;
    for (std::size_t i = 0; i < n; ++i)
      if (owner[i] == r) members.push_back(static_cast<std::uint32_t>(i));
    const std::size_t owned = members.size();
    members.insert(members.end(), ghosts[r].begin(), ghosts[r].end());
    State& s = split.ranks[r].state;
    ParticleStore& p = s.particles;
    p.resize(members.size());
    p.rolling_history = all.rolling_history;
    for (std::size_t l = 0; l < members.size(); ++l) {
      put_bead(p, l, bead_record(all, members[l], false));
      local_of[members[l]] = static_cast<std::uint32_t>(l);
      if (l < owned) p.set_wall_slots(l, all.wall_slots_of(members[l]), all.wall_rolling_of(members[l]));
    }
    p.ghosts = members.size() - owned;
    // The springs of the pairs this rank evaluates: those whose keeper it
    // owns (GhostPairs), so that each pair's history is in one place.
    std::vector<LocalPair> pairs;
    for_each_carried(carry, [&](std::uint32_t i, std::uint32_t j, Vec3 spring, Vec3 rolling) {
      const std::uint32_t li = local_of[i], lj = local_of[j];
      if (li == kAbsent || lj == kAbsent) return;
      if ((pair_keeper(all.id[i], all.id[j]) == all.id[i] ? li : lj) >= owned) return;
      if (li < lj)
        pairs.push_back({li, lj, spring, rolling});
      else
        pairs.push_back({lj, li, mirrored(spring), mirrored(rolling)});
    });
    lay_local_pairs(pairs, members.size(), whole.neighbors.history_width, s.neighbors);
    for (std::uint32_t m : members) local_of[m] = kAbsent;
    s.time = whole.time;
    s.step = whole.step;
    s.rebuilds = whole.rebuilds;
    s.loads = whole.loads;
    s.diagnostics = whole.diagnostics;
    s.overlap_beyond_steps = whole.overlap_beyond_steps;
  }
  link_ghosts(split);
  return split;
}

PartRecords summary_of(const State& part) {
  const ParticleStore& p = part.particles;
  PartRecords out;
  out.header.time = part.time;
  out.header.step = part.step;
  out.header.rebuilds = part.rebuilds;
  out.header.overlap_beyond_steps = part.overlap_beyond_steps;
  out.header.history_width = part.neighbors.history_width;
  out.header.rolling_history = p.rolling_history;
  out.header.bodies = static_cast<std::uint32_t>(part.loads.size());
  out.header.diagnostics = part.diagnostics;
  if (p.ghosts > 0) out.header.diagnostics.contacts = owned_contacts(part);
  out.loads = part.loads;
  return out;
}

PartRecords records_of(const State& part) {
  const ParticleStore& p = part.particles;
  PartRecords out = summary_of(part);
  out.beads.resize(p.owned());
  for (std::size_t l = 0; l < p.owned(); ++l) out.beads[l] = bead_record(p, l, true);
  // The pairs this rank keeps: those whose keeper it owns (GhostPairs).
  SpringCarry carry;
  collect_springs(part.neighbors, carry);
  for_each_carried(carry, [&](std::uint32_t li, std::uint32_t lj, Vec3 spring, Vec3 rolling) {
    const std::uint32_t keeper = pair_keeper(p.id[li], p.id[lj]) == p.id[li] ? li : lj;
    if (keeper < p.owned()) out.pairs.push_back({p.id[li], p.id[lj], spring, rolling});
  });
  return out;
}

State whole_of(const std::vector<PartRecords>& parts) {
  if (parts.empty()) throw std::invalid_argument("whole_of: no parts");
  std::uint32_t top = 0;
  std::size_t total = 0;
  for (const PartRecords& part : parts) {
    for (const BeadRecord& b : part.beads) top = std::max(top, b.id);
    total += part.beads.size();
  }
  // Where each id's record is: its part and place there.
  std::vector<std::uint32_t> part_of(top + 1, kAbsent), place_of(top + 1, kAbsent);
  for (std::uint32_t r = 0; r < parts.size(); ++r)
    for (std::uint32_t k = 0; k < parts[r].beads.size(); ++k) {
      const std::uint32_t id = parts[r].beads[k].id;
      if (part_of[id] != kAbsent) throw std::logic_error("whole_of: a bead owned by two ranks");
      part_of[id] = r;
      place_of[id] = k;
    }
  const PartHeader& head = parts[0].header;
  State whole;
  ParticleStore& all = whole.particles;
  all.resize(total);
  all.rolling_history = head.rolling_history != 0;
  std::vector<std::uint32_t> whole_index(top + 1, kAbsent);
  std::size_t next = 0;
  for (std::uint32_t id = 0; id <= top; ++id) {
    if (part_of[id] == kAbsent) continue;
    const BeadRecord& b = parts[part_of[id]].beads[place_of[id]];
    put_bead(all, next, b);
    all.set_wall_slots(next, b.slots, b.rolling);
    whole_index[id] = static_cast<std::uint32_t>(next++);
  }
  std::vector<LocalPair> pairs;
  for (const PartRecords& part : parts)
    for (const PairRecord& q : part.pairs) {
      if (q.a > top || q.b > top || whole_index[q.a] == kAbsent || whole_index[q.b] == kAbsent)
        throw std::logic_error("whole_of: a spring of a bead that no rank owns");
      const std::uint32_t wa = whole_index[q.a], wb = whole_index[q.b];
      if (wa < wb)
        pairs.push_back({wa, wb, q.spring, q.rolling});
      else
        pairs.push_back({wb, wa, mirrored(q.spring), mirrored(q.rolling)});
    }
  lay_local_pairs(pairs, total, head.history_width, whole.neighbors);
  whole.time = head.time;
  whole.step = head.step;
  whole.rebuilds = head.rebuilds;
  // The counts summed (each pair is counted by the rank that evaluates it), the extremes taken.
  whole.diagnostics = head.diagnostics;
  for (std::size_t r = 1; r < parts.size(); ++r) {
    const StepDiagnostics& d = parts[r].header.diagnostics;
    StepDiagnostics& w = whole.diagnostics;
    w.contacts += d.contacts;
    w.wall_contacts += d.wall_contacts;
    w.lost_wall_histories += d.lost_wall_histories;
    w.culled_wall_tests += d.culled_wall_tests;
    if (d.max_overlap_fraction > w.max_overlap_fraction) {
      w.max_overlap_fraction = d.max_overlap_fraction;
      w.max_overlap_with_wall = d.max_overlap_with_wall;
    }
    w.max_speed = std::max(w.max_speed, d.max_speed);
    w.found_nan = w.found_nan || d.found_nan;
  }
  whole.loads.assign(head.bodies, BodyLoad{});
  for (const PartRecords& part : parts) {
    for (std::size_t k = 0; k < whole.loads.size() && k < part.loads.size(); ++k) whole.loads[k] += part.loads[k];
    whole.overlap_beyond_steps = std::max(whole.overlap_beyond_steps, part.header.overlap_beyond_steps);
  }
  return whole;
}

State gather_state(const SplitState& split) {
  std::vector<PartRecords> parts;
  parts.reserve(split.ranks.size());
  for (const RankPart& part : split.ranks) parts.push_back(records_of(part.state));
  return whole_of(parts);
}

void link_ghosts(SplitState& split) {
  std::uint32_t top = 0;
  for (const RankPart& part : split.ranks) top = std::max(top, largest_id(part.state.particles.id));
  std::vector<std::uint32_t> rank_of(top + 1, kAbsent), index_of(top + 1, kAbsent);
  for (std::uint32_t r = 0; r < split.ranks.size(); ++r) {
    const ParticleStore& p = split.ranks[r].state.particles;
    for (std::size_t l = 0; l < p.owned(); ++l) {
      rank_of[p.id[l]] = r;
      index_of[p.id[l]] = static_cast<std::uint32_t>(l);
    }
  }
  for (RankPart& part : split.ranks) {
    const ParticleStore& p = part.state.particles;
    part.ghost_rank.resize(p.ghosts);
    part.ghost_index.resize(p.ghosts);
    for (std::size_t g = 0; g < p.ghosts; ++g) {
      const std::uint32_t id = p.id[p.owned() + g];
      if (rank_of[id] == kAbsent) throw std::logic_error("link_ghosts: a ghost that no rank owns");
      part.ghost_rank[g] = rank_of[id];
      part.ghost_index[g] = index_of[id];
    }
  }
}

void return_ghost_forces(SplitState& split) {
  // Owner by owner, in the order MPI's ranks add them (from rank 0 up, each
  // rank's ghosts in its order), so that the sums are the same as theirs.
  for (RankPart& part : split.ranks) {
    const ParticleStore& p = part.state.particles;
    for (std::size_t g = 0; g < p.ghosts; ++g) {
      ParticleStore& to = split.ranks[part.ghost_rank[g]].state.particles;
      const std::size_t i = part.ghost_index[g], l = p.owned() + g;
      to.force[i] += p.force[l];
      to.torque[i] += p.torque[l];
    }
  }
}

void refresh_ghosts(SplitState& split) {
  for (RankPart& part : split.ranks) {
    ParticleStore& p = part.state.particles;
    for (std::size_t g = 0; g < p.ghosts; ++g) {
      const ParticleStore& from = split.ranks[part.ghost_rank[g]].state.particles;
      const std::size_t i = part.ghost_index[g], l = p.owned() + g;
      p.position[l] = from.position[i];
      p.velocity[l] = from.velocity[i];
      p.angular_velocity[l] = from.angular_velocity[i];
    }
  }
}

}  // namespace blendem
