#include <algorithm>

#include "blendem/neighbor/list_layout.hpp"
#include "blendem/parallel/mpi_support.hpp"

namespace blendem::mpi_detail {
namespace {

// Bytes to each rank and from each (collective): counts all-to-all, then the bytes.
std::vector<std::vector<char>> swap_bytes(MpiPart& part, const std::vector<std::vector<char>>& out) {
  Timed timed{part.comm_seconds};
  const int ranks = part.size;
  std::vector<int> send_counts(ranks), receive_counts(ranks), send_at(ranks), receive_at(ranks);
  long long sent = 0, received = 0;
  for (int q = 0; q < ranks; ++q) {
    if (out[q].size() > 0x7FFFFFFF) throw std::runtime_error("MPI: a rebuild's message exceeds 2 GB");
    send_counts[q] = static_cast<int>(out[q].size());
  }
  check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, part.comm),
        "counting the rebuild's messages");
  for (int q = 0; q < ranks; ++q) {
    send_at[q] = static_cast<int>(sent), receive_at[q] = static_cast<int>(received);
    sent += send_counts[q], received += receive_counts[q];
    if (sent > 0x7FFFFFFF || received > 0x7FFFFFFF) throw std::runtime_error("MPI: a rebuild's messages exceed 2 GB");
  }
  std::vector<char> flat_out(static_cast<std::size_t>(sent)), flat_in(static_cast<std::size_t>(received));
  for (int q = 0; q < ranks; ++q)
    if (!out[q].empty()) std::memcpy(flat_out.data() + send_at[q], out[q].data(), out[q].size());
  check(MPI_Alltoallv(flat_out.data(), send_counts.data(), send_at.data(), MPI_BYTE, flat_in.data(),
                      receive_counts.data(), receive_at.data(), MPI_BYTE, part.comm),
        "the rebuild's exchange");
  part.bytes_sent += static_cast<std::uint64_t>(sent - send_counts[part.rank]);
  std::vector<std::vector<char>> in(ranks);
  for (int q = 0; q < ranks; ++q) in[q].assign(flat_in.data() + receive_at[q], flat_in.data() + receive_at[q] + receive_counts[q]);
  return in;
}

// Bead `from` moved down to `to` (< from) with its wall set.
void move_bead(ParticleStore& p, std::size_t from, std::size_t to) {
  put_bead(p, to, bead_record(p, from, false));
  p.wall_set[to] = p.wall_set[from];
}

}  // namespace

// A rebuild with the cut kept: the beads that left this rank's box go to the
// ranks that now own them with their wall slots and the springs of the pairs
// whose keeper they are (the pairs they evaluate: GhostPairs); every
// rank then sends each other rank its beads within the halo of that rank's
// box as ghosts. Only messages between ranks whose boxes meet carry anything.
void rebuild_locally(const Model& model, MpiPart& part) {
  State& st = part.mine.state;
  ParticleStore& p = st.particles;
  MpiPart::Scratch& x = part.scratch;
  const int ranks = part.size;
  const std::size_t owned = p.owned();
  const double halo = halo_of(model, p);
  // The live springs by the old local indices, each pair from its row's
  // side; the ids those indices had (the part is laid out afresh in place).
  collect_springs(st.neighbors, x.carry);
  x.old_id.assign(p.id.begin(), p.id.end());
  std::uint32_t top = 0;
  for (std::uint32_t id : p.id) top = std::max(top, id);
  x.destination.assign(top + 1, -1);
  // The migrants out (with their wall slots), the others moved down in order.
  std::vector<std::vector<BeadRecord>> leaving(ranks);
  std::size_t kept = 0;
  for (std::size_t l = 0; l < owned; ++l) {
    const int to = static_cast<int>(owner_of(part.cut, p.position[l]));
    if (to != part.rank) {
      leaving[to].push_back(bead_record(p, l, true));
      x.destination[p.id[l]] = to;
    } else {
      if (kept != l) move_bead(p, l, kept);
      ++kept;
    }
  }
  // A pair's spring is kept by the owner of its keeper (GhostPairs):
  // it goes with that bead, and stays when only the other one leaves.
  std::vector<std::vector<PairRecord>> leaving_pairs(ranks);
  const bool with_rolling = st.neighbors.history_width == kRollingHistory;
  const SpringCarry& was = x.carry;
  auto rolling_of = [&](std::uint32_t k) { return with_rolling ? was.rolling[k] : Vec3{}; };
  auto lower_left = [&](std::uint32_t i, std::uint32_t k) {
    return x.destination[pair_keeper(x.old_id[i], x.old_id[was.partner[k]])];
  };
  if (!was.offsets.empty())
    for (std::uint32_t i = 0; i + 1 < was.offsets.size(); ++i)
      for (std::uint32_t k = was.offsets[i]; k < was.offsets[i + 1]; ++k)
        if (const int to = lower_left(i, k); to >= 0)
          leaving_pairs[to].push_back({x.old_id[i], x.old_id[was.partner[k]], was.spring[k], rolling_of(k)});
  std::vector<std::vector<char>> out(ranks);
  for (int q = 0; q < ranks; ++q) {
    put_records(out[q], leaving[q]);
    put_records(out[q], leaving_pairs[q]);
  }
  const std::vector<std::vector<char>> in = swap_bytes(part, out);
  std::vector<BeadRecord> arrivals;
  std::vector<PairRecord> arrived_pairs;
  for (int q = 0; q < ranks; ++q) {
    const char* at = in[q].data();
    const char* end = at + in[q].size();
    for (const BeadRecord& b : records_in<BeadRecord>(at, end)) arrivals.push_back(b);
    for (const PairRecord& r : records_in<PairRecord>(at, end)) arrived_pairs.push_back(r);
  }
  // Ghosts: to each other rank, the beads owned here now within the halo of its box.
  std::vector<std::vector<char>> ghosts_out(ranks);
  part.send_ids.assign(ranks, {});
  for (int q = 0; q < ranks; ++q) {
    if (q == part.rank) continue;
    std::vector<BeadRecord> sent;
    for (std::size_t l = 0; l < kept; ++l)
      if (distance_to(part.cut.boxes[q], p.position[l]) <= halo) {
        sent.push_back(bead_record(p, l, false));
        part.send_ids[q].push_back(p.id[l]);
      }
    for (const BeadRecord& b : arrivals)
      if (distance_to(part.cut.boxes[q], b.position) <= halo) {
        BeadRecord g = b;
        g.slots = WallSlots{};
        g.rolling = WallRolling{};
        sent.push_back(g);
        part.send_ids[q].push_back(b.id);
      }
    put_records(ghosts_out[q], sent);
  }
  const std::vector<std::vector<char>> ghosts_in = swap_bytes(part, ghosts_out);
  std::vector<BeadRecord> ghosts;
  std::vector<std::uint32_t> ghost_from;
  for (int q = 0; q < ranks; ++q) {
    const char* at = ghosts_in[q].data();
    for (const BeadRecord& b : records_in<BeadRecord>(at, at + ghosts_in[q].size())) {
      ghosts.push_back(b);
      ghost_from.push_back(static_cast<std::uint32_t>(q));
    }
  }
  // The part in place: the beads that stayed, the arrivals, the ghosts.
  const std::size_t owned_now = kept + arrivals.size(), n = owned_now + ghosts.size();
  p.resize(n);
  p.ghosts = ghosts.size();
  for (std::size_t k = 0; k < arrivals.size(); ++k) {
    put_bead(p, kept + k, arrivals[k]);
    p.wall_set[kept + k] = kNoWallSet;
    p.set_wall_slots(kept + k, arrivals[k].slots, arrivals[k].rolling);
  }
  for (std::size_t g = 0; g < ghosts.size(); ++g) {
    put_bead(p, owned_now + g, ghosts[g]);
    p.wall_set[owned_now + g] = kNoWallSet;
  }
  for (std::uint32_t id : p.id) top = std::max(top, id);
  x.local.assign(top + 1, 0xFFFFFFFFu);
  for (std::size_t l = 0; l < n; ++l) x.local[p.id[l]] = static_cast<std::uint32_t>(l);
  // Springs: this rank's own whose keeper stayed (from the old
  // carry, by the old indices' ids) and those that came with the arrivals,
  // into the carry that the next rebuild takes them from, row by row (a
  // counting sort, in two passes over both: within a row the carry is
  // searched, in any order). A pair whose other bead is out of reach now has opened.
  constexpr std::uint32_t kGone = 0xFFFFFFFFu;
  auto now_of_old = [&](std::uint32_t old) { return x.local[x.old_id[old]]; };
  auto now_of_id = [&](std::uint32_t id) { return id <= top ? x.local[id] : kGone; };
  SpringCarry& carry = st.work.spring_carry;
  carry.offsets.assign(n + 1, 0);
  // Calls place(row, partner, spring, rolling) for every pair kept, in the new indices.
  auto each_kept = [&](auto place) {
    if (!was.offsets.empty())
      for (std::uint32_t i = 0; i + 1 < was.offsets.size(); ++i)
        for (std::uint32_t k = was.offsets[i]; k < was.offsets[i + 1]; ++k) {
          if (lower_left(i, k) >= 0) continue;  // it left with its bead
          const std::uint32_t a = now_of_old(i), b = now_of_old(was.partner[k]);
          if (a == kGone || b == kGone) continue;
          if (a < b)
            place(a, b, was.spring[k], rolling_of(k));
          else
            place(b, a, mirrored(was.spring[k]), mirrored(rolling_of(k)));
        }
    for (const PairRecord& q : arrived_pairs) {
      const std::uint32_t a = now_of_id(q.a), b = now_of_id(q.b);
      if (a == kGone || b == kGone) continue;
      if (a < b)
        place(a, b, q.spring, q.rolling);
      else
        place(b, a, mirrored(q.spring), mirrored(q.rolling));
    }
  };
  each_kept([&](std::uint32_t row, std::uint32_t, Vec3, Vec3) { ++carry.offsets[row + 1]; });
  for (std::size_t i = 0; i < n; ++i) carry.offsets[i + 1] += carry.offsets[i];
  const std::size_t kept_pairs = carry.offsets[n];
  x.next.assign(carry.offsets.begin(), carry.offsets.end() - 1);  // each row's next place
  // The old carry is read until the last pair is placed: the new one is the
  // workspace's own, never x.carry.
  carry.partner.resize(kept_pairs);
  carry.spring.resize(kept_pairs);
  carry.rolling.resize(with_rolling ? kept_pairs : 0);
  each_kept([&](std::uint32_t row, std::uint32_t partner, Vec3 spring, Vec3 rolling) {
    const std::uint32_t at = x.next[row]++;
    carry.partner[at] = partner;
    carry.spring[at] = spring;
    if (with_rolling) carry.rolling[at] = rolling;
  });
  part.mine.ghost_rank = ghost_from;
  part.mine.ghost_index.clear();  // the ghosts come by their owners' send lists
  part.receive_slots.assign(ranks, {});
  for (std::size_t g = 0; g < ghost_from.size(); ++g)
    part.receive_slots[ghost_from[g]].push_back(static_cast<std::uint32_t>(owned_now + g));
}

}  // namespace blendem::mpi_detail
