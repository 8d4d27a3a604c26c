#pragma once
// One case's state split across ranks (issue 29), held in one process: each
// rank's State has the beads it owns (domain/bisection.hpp's boxes) first and
// then, as ghosts, the other ranks' beads within the halo of its box; the
// pairs' springs and the owned beads' wall slots go with them. What MPI ranks
// exchange, played out over States in memory, so that the decomposition is
// tested against one process on one machine before any message is sent.
//
// Each pair is evaluated on one rank alone, the one that owns its keeper
// (pair_keeper: one of its two beads, by their ids), which keeps its history (GhostPairs, neighbor/verlet_list.hpp): the
// reactions on a ghost go back to its owner, which adds them. A rank's own
// beads come out as in one process to round-off (the sums in another order),
// and a step needs two exchanges between neighbouring ranks: the ghosts'
// motion after the drift, their forces after the pair phase.
#include <cstdint>
#include <vector>

#include "blendem/domain/bisection.hpp"
#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

struct RankPart {
  State state;  // owned beads first, then state.particles.ghosts ghosts
  // Per ghost g (local index owned() + g): the rank that owns it and its index there.
  std::vector<std::uint32_t> ghost_rank, ghost_index;
};

struct SplitState {
  Decomposition cut;
  double halo = 0;  // m, 2·R_max + skin: the list's reach around a box
  std::vector<RankPart> ranks;
};

// The list's reach: a bead farther than this from a box has no pair listed
// with the box's beads until the next rebuild.
double halo_of(const Model& model, const ParticleStore& particles);

// The box that the cuts divide: the model's domain, grown to hold every bead.
Box split_domain(const Model& model, const ParticleStore& particles);

// Splits `whole` (one process's state, without ghosts) by `cut`: each rank's
// owned beads in `whole`'s order, then its ghosts in `whole`'s order, with the
// springs of the pairs it evaluates (its own: GhostPairs) and its owned beads'
// wall slots. The ranks' States keep `whole`'s clock and counters and are not
// initialized (initialize them, or adopt them in the middle of a step).
SplitState split_state(const Model& model, const State& whole, const Decomposition& cut);
// The same, cut by bead counts into `ranks` boxes.
SplitState split_state(const Model& model, const State& whole, unsigned ranks);

// One rank's part as plain records (trivially copyable, so that MPI moves
// them as bytes): its owned beads with their wall slots, and the springs of
// the pairs it keeps, each pair's on the rank that owns its keeper.
struct BeadRecord {
  std::uint32_t id = 0;
  std::uint16_t type = 0;
  double radius = 0, inv_mass = 0, inv_inertia = 0;
  Vec3 position, velocity, angular_velocity, force, torque;
  WallSlots slots;
  WallRolling rolling;
};
struct PairRecord {
  std::uint32_t a = 0, b = 0;  // ids; the springs from a's side
  Vec3 spring, rolling;
};
// What a rank's part carries besides its records: the clock and counters,
// the same on every rank, and its bodies' loads.
struct PartHeader {
  double time = 0;
  std::uint64_t step = 0, rebuilds = 0, overlap_beyond_steps = 0;
  std::uint32_t history_width = 0, rolling_history = 0, bodies = 0, padding = 0;
  StepDiagnostics diagnostics;
};
struct PartRecords {
  PartHeader header;
  std::vector<BodyLoad> loads;
  std::vector<BeadRecord> beads;
  std::vector<PairRecord> pairs;
};
PartRecords records_of(const State& part);
// Its header and loads alone (no beads, no pairs): what a series row sums.
PartRecords summary_of(const State& part);

// Bead l of `p` as a record (its wall slots only `with_walls`), and a record
// put into slot l of a sized store (the wall slots not: they go through
// set_wall_slots).
BeadRecord bead_record(const ParticleStore& p, std::size_t l, bool with_walls);
void put_bead(ParticleStore& p, std::size_t l, const BeadRecord& b);

// The beads of `whole` (put together from `parts`) that `cut` gives to
// another rank than the part they came from.
std::size_t migrants(const std::vector<PartRecords>& parts, const State& whole, const Decomposition& cut);

// The parts put together: every owned bead once, in id order, with its wall
// slots and each kept pair's springs; the loads summed over the parts. Not
// initialized. Throws std::logic_error when a bead comes twice.
State whole_of(const std::vector<PartRecords>& parts);

// Every live spring of a part's list into `out`, by ids, from its row's side
// (ghosts' pairs too); `scratch` the carry they are collected through.
void live_pairs(const State& part, SpringCarry& scratch, std::vector<PairRecord>& out);

// Pairs by local index (row < partner) with their springs from the row's
// side, laid into `list` as its rows: a list of the live pairs alone, which
// the next rebuild carries into a full one. Sorts `pairs`.
struct LocalPair {
  std::uint32_t row = 0, partner = 0;
  Vec3 spring, rolling;
};
void lay_local_pairs(std::vector<LocalPair>& pairs, std::size_t beads, unsigned history_width, NeighborList& list);

// Every rank's owned beads back in one State: whole_of(records_of(each)).
State gather_state(const SplitState& split);

// Finds each ghost's owner and its index there (by id), after the ranks'
// lists were rebuilt (a re-sort moves the owned beads).
void link_ghosts(SplitState& split);

// Copies each ghost's position, velocity and spin from its owner: the first
// exchange of a step, between the drift and the forces.
void refresh_ghosts(SplitState& split);

// Adds the force and torque that each rank's pairs put on its ghosts to their
// owners' beads: the second exchange, between the forces and the closing kick.
void return_ghost_forces(SplitState& split);

}  // namespace blendem
