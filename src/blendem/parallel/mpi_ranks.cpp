#include "blendem/parallel/mpi_ranks.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "blendem/integrate/guards.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/neighbor/list_layout.hpp"
#include "blendem/neighbor/rebuild_and_resort.hpp"

namespace blendem {
namespace {

static_assert(std::is_trivially_copyable_v<BeadRecord> && std::is_trivially_copyable_v<PairRecord> &&
              std::is_trivially_copyable_v<PartHeader> && std::is_trivially_copyable_v<BodyLoad>);

// Adds the wall time of its scope to a counter.
struct Timed {
  double& seconds;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  ~Timed() { seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
};

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

template <class T>
void put(std::vector<char>& bytes, const T* data, std::size_t count) {
  const std::size_t at = bytes.size();
  bytes.resize(at + count * sizeof(T));
  if (count) std::memcpy(bytes.data() + at, data, count * sizeof(T));
}

template <class T>
void take(const char*& at, const char* end, T* data, std::size_t count) {
  if (static_cast<std::size_t>(end - at) < count * sizeof(T)) throw std::runtime_error("MPI: a short part");
  if (count) std::memcpy(data, at, count * sizeof(T));
  at += count * sizeof(T);
}

// Keeps this rank's part of `split` and, from the others' ghosts, what it
// sends to whom; the ghosts it receives from each rank.
void keep_part(SplitState& split, MpiPart& part) {
  const int ranks = part.size;
  part.cut = split.cut;
  part.send_ids.assign(ranks, {});
  for (int q = 0; q < ranks; ++q) {
    if (q == part.rank) continue;
    const RankPart& other = split.ranks[q];
    const ParticleStore& p = other.state.particles;
    for (std::size_t g = 0; g < p.ghosts; ++g)
      if (other.ghost_rank[g] == static_cast<std::uint32_t>(part.rank)) part.send_ids[q].push_back(p.id[p.owned() + g]);
  }
  part.mine = std::move(split.ranks[part.rank]);
  part.receive_slots.assign(ranks, {});
  const ParticleStore& p = part.mine.state.particles;
  for (std::size_t g = 0; g < p.ghosts; ++g)
    part.receive_slots[part.mine.ghost_rank[g]].push_back(static_cast<std::uint32_t>(p.owned() + g));
}

// The send lists as local indices, after a rebuild that may have re-sorted the owned beads.
void index_sends(MpiPart& part) {
  const ParticleStore& p = part.mine.state.particles;
  std::uint32_t top = 0;
  for (std::uint32_t id : p.id) top = std::max(top, id);
  for (const auto& ids : part.send_ids)
    for (std::uint32_t id : ids) top = std::max(top, id);
  std::vector<std::uint32_t> local(top + 1, 0xFFFFFFFFu);
  for (std::size_t l = 0; l < p.owned(); ++l) local[p.id[l]] = static_cast<std::uint32_t>(l);
  part.send_index.assign(part.send_ids.size(), {});
  for (std::size_t q = 0; q < part.send_ids.size(); ++q)
    for (std::uint32_t id : part.send_ids[q]) {
      if (local[id] == 0xFFFFFFFFu) throw std::logic_error("MPI: a ghost that its owner does not hold");
      part.send_index[q].push_back(local[id]);
    }
}

// Each ghost's position, velocity and spin from its owner.
void exchange_ghosts(MpiPart& part) {
  Timed timed{part.comm_seconds};
  ParticleStore& p = part.mine.state.particles;
  const int ranks = part.size;
  std::vector<std::vector<Vec3>> out(ranks), in(ranks);
  std::vector<MPI_Request> requests;
  for (int q = 0; q < ranks; ++q) {
    if (!part.receive_slots[q].empty()) {
      in[q].resize(3 * part.receive_slots[q].size());
      requests.emplace_back();
      check(MPI_Irecv(in[q].data(), static_cast<int>(in[q].size() * 3), MPI_DOUBLE, q, 1, part.comm,
                      &requests.back()),
            "receiving ghosts");
    }
  }
  for (int q = 0; q < ranks; ++q) {
    if (part.send_index[q].empty()) continue;
    std::vector<Vec3>& o = out[q];
    o.reserve(3 * part.send_index[q].size());
    for (std::uint32_t i : part.send_index[q]) {
      o.push_back(p.position[i]);
      o.push_back(p.velocity[i]);
      o.push_back(p.angular_velocity[i]);
    }
    part.bytes_sent += o.size() * sizeof(Vec3);
    requests.emplace_back();
    check(MPI_Isend(o.data(), static_cast<int>(o.size() * 3), MPI_DOUBLE, q, 1, part.comm, &requests.back()),
          "sending ghosts");
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "the ghosts' exchange");
  for (int q = 0; q < ranks; ++q)
    for (std::size_t k = 0; k < part.receive_slots[q].size(); ++k) {
      const std::uint32_t l = part.receive_slots[q][k];
      p.position[l] = in[q][3 * k];
      p.velocity[l] = in[q][3 * k + 1];
      p.angular_velocity[l] = in[q][3 * k + 2];
    }
}

// Every rank's records, on every rank (`root` < 0) or on `root` alone (the
// others get none back).
std::vector<PartRecords> gather_records(MpiPart& part, int root) {
  Timed timed{part.comm_seconds};
  const std::vector<char> mine = bytes_of(records_of(part.mine.state));
  const int ranks = part.size;
  long long size = static_cast<long long>(mine.size());
  std::vector<long long> sizes(ranks);
  check(MPI_Allgather(&size, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, part.comm), "counting the parts");
  std::vector<int> counts(ranks), offsets(ranks);
  long long total = 0;
  for (int q = 0; q < ranks; ++q) {
    if (total + sizes[q] > 0x7FFFFFFF) throw std::runtime_error("MPI: the parts exceed 2 GB (a gather of the state)");
    offsets[q] = static_cast<int>(total);
    counts[q] = static_cast<int>(sizes[q]);
    total += sizes[q];
  }
  const bool here = root < 0 || root == part.rank;
  std::vector<char> all(here ? static_cast<std::size_t>(total) : 0);
  if (root < 0) {
    check(MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, all.data(), counts.data(),
                         offsets.data(), MPI_BYTE, part.comm),
          "gathering the parts");
    part.bytes_sent += mine.size() * static_cast<std::uint64_t>(ranks - 1);
  } else {
    check(MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, all.data(), counts.data(), offsets.data(),
                      MPI_BYTE, root, part.comm),
          "gathering the parts");
    if (part.rank != root) part.bytes_sent += mine.size();
  }
  std::vector<PartRecords> parts;
  if (here)
    for (int q = 0; q < ranks; ++q)
      parts.push_back(records_from(all.data() + offsets[q], all.data() + offsets[q] + counts[q]));
  return parts;
}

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

template <class T>
std::vector<T> records_in(const char*& at, const char* end) {
  if (at == end) return {};  // nothing from that rank
  std::uint64_t count = 0;
  take(at, end, &count, 1);
  std::vector<T> v(count);
  take(at, end, v.data(), count);
  return v;
}

template <class T>
void put_records(std::vector<char>& bytes, const std::vector<T>& v) {
  const std::uint64_t count = v.size();
  put(bytes, &count, 1);
  put(bytes, v.data(), v.size());
}

// A rebuild with the cut kept: the beads that left this rank's box go to the
// ranks that now own them with their wall slots and the springs of their
// pairs (this rank's list holds them from their side); every rank then sends
// each other rank its beads within the halo of that rank's box as ghosts. The
// springs of the new part are this rank's own where it held the pair, the
// migrants' where they came with them. Only messages between ranks whose
// boxes meet carry anything.
BeadRecord record_of(const ParticleStore& p, std::size_t l, bool with_walls) {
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

// Bead `from` moved down to `to` (< from) with its wall set.
void move_bead(ParticleStore& p, std::size_t from, std::size_t to) {
  p.id[to] = p.id[from], p.type[to] = p.type[from], p.radius[to] = p.radius[from];
  p.inv_mass[to] = p.inv_mass[from], p.inv_inertia[to] = p.inv_inertia[from];
  p.position[to] = p.position[from], p.velocity[to] = p.velocity[from];
  p.angular_velocity[to] = p.angular_velocity[from], p.force[to] = p.force[from], p.torque[to] = p.torque[from];
  p.wall_set[to] = p.wall_set[from];
}

void rebuild_locally(const Model& model, MpiPart& part) {
  State& st = part.mine.state;
  ParticleStore& p = st.particles;
  MpiPart::Scratch& x = part.scratch;
  const int ranks = part.size;
  const std::size_t owned = p.owned();
  const double halo = halo_of(model, p);
  live_pairs(st, x.carry, x.springs);  // by ids, from their rows' side
  std::uint32_t top = 0;
  for (std::uint32_t id : p.id) top = std::max(top, id);
  x.destination.assign(top + 1, -1);
  // The migrants out (with their wall slots), the others moved down in order.
  std::vector<std::vector<BeadRecord>> leaving(ranks);
  std::size_t kept = 0;
  for (std::size_t l = 0; l < owned; ++l) {
    const int to = static_cast<int>(owner_of(part.cut, p.position[l]));
    if (to != part.rank) {
      leaving[to].push_back(record_of(p, l, true));
      x.destination[p.id[l]] = to;
    } else {
      if (kept != l) move_bead(p, l, kept);
      ++kept;
    }
  }
  // Each migrant's pairs go with it (this rank held them from its side).
  std::vector<std::vector<PairRecord>> leaving_pairs(ranks);
  for (const PairRecord& q : x.springs) {
    const int da = q.a <= top ? x.destination[q.a] : -1, db = q.b <= top ? x.destination[q.b] : -1;
    if (da >= 0) leaving_pairs[da].push_back(q);
    if (db >= 0 && db != da) leaving_pairs[db].push_back(q);
  }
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
        sent.push_back(record_of(p, l, false));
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
  // Springs: the arrivals' for their pairs, this rank's own for the rest,
  // into the carry that the next rebuild takes them from.
  x.pairs.clear();
  auto add = [&](const PairRecord& q, bool only_if_stayed) {
    if (q.a > top || q.b > top) return;
    const std::uint32_t la = x.local[q.a], lb = x.local[q.b];
    if (la == 0xFFFFFFFFu || lb == 0xFFFFFFFFu) return;
    // A pair of an arrival is the arrival's old owner's.
    if (only_if_stayed && ((la >= kept && la < owned_now) || (lb >= kept && lb < owned_now))) return;
    if (la < lb)
      x.pairs.push_back({la, lb, q.spring, q.rolling});
    else
      x.pairs.push_back({lb, la, mirrored(q.spring), mirrored(q.rolling)});
  };
  for (const PairRecord& q : arrived_pairs) add(q, false);
  for (const PairRecord& q : x.springs) add(q, true);
  // Row by row (a counting sort: within a row the carry is searched, in any order).
  SpringCarry& carry = st.work.spring_carry;
  const bool with_rolling = st.neighbors.history_width == kRollingHistory;
  carry.offsets.assign(n + 1, 0);
  for (const LocalPair& q : x.pairs) ++carry.offsets[q.row + 1];
  for (std::size_t i = 0; i < n; ++i) carry.offsets[i + 1] += carry.offsets[i];
  carry.partner.resize(x.pairs.size());
  carry.spring.resize(x.pairs.size());
  carry.rolling.resize(with_rolling ? x.pairs.size() : 0);
  x.local.assign(carry.offsets.begin(), carry.offsets.end() - 1);  // each row's next place
  for (const LocalPair& q : x.pairs) {
    const std::uint32_t at = x.local[q.row]++;
    carry.partner[at] = q.partner;
    carry.spring[at] = q.spring;
    if (with_rolling) carry.rolling[at] = q.rolling;
  }
  part.mine.ghost_rank = ghost_from;
  part.mine.ghost_index.clear();  // the ghosts come by their owners' send lists
  part.receive_slots.assign(ranks, {});
  for (std::size_t g = 0; g < ghost_from.size(); ++g)
    part.receive_slots[ghost_from[g]].push_back(static_cast<std::uint32_t>(owned_now + g));
}

}  // namespace

std::vector<char> bytes_of(const PartRecords& part) {
  std::vector<char> bytes;
  const std::uint64_t counts[3] = {part.loads.size(), part.beads.size(), part.pairs.size()};
  put(bytes, &part.header, 1);
  put(bytes, counts, 3);
  put(bytes, part.loads.data(), part.loads.size());
  put(bytes, part.beads.data(), part.beads.size());
  put(bytes, part.pairs.data(), part.pairs.size());
  return bytes;
}

PartRecords records_from(const char* at, const char* end) {
  PartRecords part;
  std::uint64_t counts[3];
  take(at, end, &part.header, 1);
  take(at, end, counts, 3);
  part.loads.resize(counts[0]);
  part.beads.resize(counts[1]);
  part.pairs.resize(counts[2]);
  take(at, end, part.loads.data(), part.loads.size());
  take(at, end, part.beads.data(), part.beads.size());
  take(at, end, part.pairs.data(), part.pairs.size());
  return part;
}

MpiPart split_across(const Model& model, const State& whole, MPI_Comm comm) {
  MpiPart part;
  part.comm = comm;
  check(MPI_Comm_rank(comm, &part.rank), "MPI_Comm_rank");
  check(MPI_Comm_size(comm, &part.size), "MPI_Comm_size");
  SplitState split = split_state(model, whole, static_cast<unsigned>(part.size));
  keep_part(split, part);
  index_sends(part);
  return part;
}

void initialize_across(const Model& model, MpiPart& part) {
  initialize(model, part.mine.state);
  index_sends(part);  // the first build re-sorts
}

RankStepOutcome step_across(const Model& model, MpiPart& part, const RankStepSettings& settings) {
  RankStepOutcome outcome;
  const double moved_here = open_step(model, part.mine.state);
  double moved = part.mine.state.particles.owned() > 0 ? moved_here : 0;  // an empty rank has no list: ∞
  exchange_ghosts(part);
  {
    Timed timed{part.comm_seconds};
    check(MPI_Allreduce(MPI_IN_PLACE, &moved, 1, MPI_DOUBLE, MPI_MAX, part.comm), "the largest displacement");
  }
  if (moved > kRebuildDisplacementFraction * model.neighbor.skin) {
    ++part.rebuilds;
    outcome.rebuilt = true;
    // The counts in the boxes: the cut is made again (the whole through
    // every rank) only when they have drifted apart; else the beads move
    // between neighbouring ranks alone.
    std::vector<double> counts(part.size, 0);
    const ParticleStore& p = part.mine.state.particles;
    std::size_t leaving = 0;
    for (std::size_t l = 0; l < p.owned(); ++l) {
      const unsigned to = owner_of(part.cut, p.position[l]);
      counts[to] += 1;
      leaving += to != static_cast<unsigned>(part.rank);
    }
    {
      Timed timed{part.comm_seconds};
      check(MPI_Allreduce(MPI_IN_PLACE, counts.data(), part.size, MPI_DOUBLE, MPI_SUM, part.comm), "the boxes' counts");
    }
    std::vector<std::size_t> whole_counts(counts.begin(), counts.end());
    if (imbalance(whole_counts) > settings.rebalance_above) {
      std::vector<PartRecords> parts = gather_records(part, -1);
      Timed resplit{part.resplit_seconds};
      const State whole = whole_of(parts);
      const Decomposition cut = bisect(whole.particles.position, split_domain(model, whole.particles), part.size);
      std::vector<std::uint32_t> was;  // by id, the rank that owned it
      for (std::uint32_t q = 0; q < parts.size(); ++q)
        for (const BeadRecord& b : parts[q].beads) {
          if (b.id >= was.size()) was.resize(b.id + 1, 0);
          was[b.id] = q;
        }
      for (std::size_t i = 0; i < whole.particles.size(); ++i)
        outcome.migrated += owner_of(cut, whole.particles.position[i]) != was[whole.particles.id[i]];
      SplitState split = split_state(model, whole, cut);
      keep_part(split, part);
      outcome.rebalanced = true;
    } else {
      double moving = static_cast<double>(leaving);
      {
        Timed timed{part.comm_seconds};
        check(MPI_Allreduce(MPI_IN_PLACE, &moving, 1, MPI_DOUBLE, MPI_SUM, part.comm), "the migrants' count");
      }
      outcome.migrated = static_cast<std::size_t>(moving);
      Timed resplit{part.resplit_seconds};
      rebuild_locally(model, part);
    }
    adopt(model, part.mine.state, !outcome.rebalanced);
  }
  int fault = 0;
  std::string what;
  try {
    close_step(model, part.mine.state, moved);
  } catch (const StepFault& e) {
    fault = 1;
    what = e.what();
  }
  {
    Timed timed{part.comm_seconds};
    check(MPI_Allreduce(MPI_IN_PLACE, &fault, 1, MPI_INT, MPI_MAX, part.comm), "the guards");
  }
  if (fault) throw StepFault(what.empty() ? "a guard tripped on another rank" : what);
  if (outcome.rebuilt) index_sends(part);
  return outcome;
}

State gather_across(MpiPart& part) { return whole_of(gather_records(part, -1)); }

std::optional<State> gather_on_root(MpiPart& part) {
  std::vector<PartRecords> parts = gather_records(part, 0);
  if (parts.empty()) return std::nullopt;
  return whole_of(parts);
}

}  // namespace blendem
