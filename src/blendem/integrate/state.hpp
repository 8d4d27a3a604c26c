#pragma once
// The state: everything that changes during a run, split into what a
// checkpoint holds (State) and the step's workspace (StepWorkspace).
#include <array>
#include <cstdint>
#include <vector>

#include "blendem/neighbor/cell_grid.hpp"
#include "blendem/neighbor/verlet_list.hpp"
#include "blendem/particles/particle_store.hpp"
#include "blendem/walls/body.hpp"

namespace blendem {

// What the walls of one body felt in the last force evaluation.
struct BodyLoad {
  Vec3 force;         // N, exerted by the particles on the body
  double torque = 0;  // N·m, exerted by the body on the particles about its axis
  double power = 0;   // W, rate of work of the body on the particles
  BodyLoad& operator+=(const BodyLoad& o) {
    force += o.force;
    torque += o.torque;
    power += o.power;
    return *this;
  }
};

// Per-block partial results, so that diagnostics are thread-count independent.
struct BlockDiagnostics {
  std::uint64_t pair_entries_in_contact = 0;  // pairs in contact, each once
  std::uint64_t wall_contacts = 0;
  std::uint64_t lost_wall_histories = 0;     // more wall contacts than slots
  std::uint64_t culled_wall_tests = 0;       // bead–body tests skipped as out of reach
  double max_overlap_fraction = 0;
  std::uint32_t max_overlap_particle = 0;    // array index
  // The partner of that contact: a particle's array index, or a wall shape.
  std::uint32_t max_overlap_partner = 0;
  bool max_overlap_with_wall = false;
  double max_speed2 = 0;
  std::uint32_t fastest_particle = 0;
  bool found_nan = false;
  std::uint32_t nan_particle = 0;
};

struct StepDiagnostics {
  std::uint64_t contacts = 0;       // particle–particle pairs in contact
  std::uint64_t wall_contacts = 0;
  std::uint64_t lost_wall_histories = 0;
  std::uint64_t culled_wall_tests = 0;  // bead–body tests skipped as out of reach (neighbor.wall_cull)
  double max_overlap_fraction = 0;  // of diameter
  std::uint32_t max_overlap_particle = 0;
  std::uint32_t max_overlap_partner = 0;  // particle index, or shape index when with a wall
  bool max_overlap_with_wall = false;
  double max_speed = 0;             // m/s
  std::uint32_t fastest_particle = 0;
  bool found_nan = false;
  std::uint32_t nan_particle = 0;
};

// The deepest contact over some steps and where it was, so that the log can
// say where a mixer pinches its beads (app/overlap_log.hpp).
struct OverlapRecord {
  double fraction = 0;  // of the smaller diameter in the contact
  std::uint64_t step = 0;
  double time = 0;  // s
  std::uint32_t particle_id = 0;
  // The partner's stable id, or the wall shape's global index when with_wall.
  std::uint32_t partner_id = 0;
  bool with_wall = false;
  Vec3 position, partner_position;  // m, at that step (partner_position: a bead's)
  double radius = 0, partner_radius = 0;
};

enum Phase { kPhaseIntegrate, kPhaseNeighbor, kPhasePairForces, kPhaseWallForces, kPhaseChecks, kPhaseCount };
inline constexpr const char* kPhaseNames[kPhaseCount] = {"integration", "neighbor build", "particle-particle forces",
                                                         "particle-wall forces", "checks"};

struct PhaseTimers {
  std::array<double, kPhaseCount> seconds{};
};

inline constexpr std::size_t kCullTile = 64;  // beads a tile of the wall culling; divides kReduceBlock

// What the step keeps between its calls that a checkpoint does not hold:
// derived from the model and the state by initialize() and resume(), or
// scratch sized once so that no step allocates. Nothing here changes a
// result that a resumed run would not also compute.
struct StepWorkspace {
  bool initialized = false;    // initialize() or resume() has set this workspace up
  bool nominal_masses = true;  // every particle has its material's mass (η precomputed)
  double uniform_radius = 0;   // m, the radius every particle has; 0 when they differ
  std::vector<BodyPose> poses;  // at State::time
  CellGrid grid;
  // The live springs at the last rebuild, carried into the list rebuilt in
  // place; kept so that no rebuild allocates (and faults in) its arrays afresh.
  SpringCarry spring_carry;

  // Wall culling (integrate/wall_cull.hpp), measured at each list build and
  // on resume from the list's build positions: for each bead and body
  // [i * body count + k], the turn of the body since the last build within
  // which the bead stays out of its reach; each body's angle then, and the
  // slack of its grids (√3 · spacing: the interpolant between stored bricks
  // and the constant free tiles).
  std::vector<float> cull_budget;
  std::vector<double> cull_angle, cull_slack;
  // 1 where the bead was culled from the body in the last force evaluation
  // [i * body count + k]: its wall slots were freed then and nothing has
  // touched them since, so they are not read again. Zeroed by each measure.
  std::vector<std::uint8_t> culled_last;
  // [tile * body count + k], tiles of kCullTile beads: the smallest budget of
  // the tile's beads, and 1 where every bead of the tile was culled from the
  // body in the last force evaluation (so all their culled_last are 1): while
  // the body has turned less than the floor the tile is not visited at all.
  // Both taken afresh by each measure.
  std::vector<float> tile_cull_floor;
  std::vector<std::uint8_t> tile_culled_last;
  // [block * body count + body]: the smallest cull budget of the block's beads
  // without wall slots when it was last scanned (provide_wall_sets skips a
  // block while every body has turned less); −∞ after each measure.
  std::vector<float> block_cull_floor;

  // The blocks' partial results (kReduceBlock particles a block), summed in
  // block order at the end of a step.
  std::vector<BlockDiagnostics> block_diagnostics;
  std::vector<BodyLoad> block_loads;          // [block * body count + body]
  std::vector<std::uint32_t> block_new_sets;  // wall sets handed out a block, as offsets (blocks + 1)
  // The pair phase's hand-over (integrate/pair_phase.cpp): per block, the
  // pair evaluation that last finished it; per run of the plan, the one that
  // claimed it.
  std::vector<std::uint32_t> pair_block_done;
  std::vector<std::uint32_t> run_claimed;
  std::uint32_t pair_evaluations = 0;
  // Threads asleep on a block's flag (a finished block wakes them only when
  // there are any: a wake without sleepers is a system call all the same).
  std::uint32_t pair_sleepers = 0;

  // The deepest contact since the run loop last looked, and since the run
  // (or its resume) began; taken after each step's forces (note_overlaps).
  OverlapRecord deepest_since_look, deepest_of_run;
  // Since then, the stretches of steps whose deepest overlap lay beyond
  // guards.max_overlap, and the longest of them (steps).
  std::uint64_t overlap_excursions = 0, longest_overlap_excursion = 0;

  PhaseTimers timers;  // s a phase, since the workspace was made
  // The next rebuild takes its springs from spring_carry as it is (adopt:
  // a rank's part whose springs were put there), not from the list.
  bool springs_carried = false;
};

// The state: what a checkpoint holds (io/checkpoint.cpp), and with the model
// all that the next step depends on; `work` is the step's own, rebuilt from
// these on resume.
struct State {
  double time = 0;  // s
  std::uint64_t step = 0;
  ParticleStore particles;  // with each bead's wall springs
  NeighborList neighbors;   // with each pair's tangential spring and the positions at its build
  std::uint64_t rebuilds = 0;     // list builds so far (every resort_every-th re-sorts)
  std::vector<BodyLoad> loads;    // of the last force evaluation
  StepDiagnostics diagnostics;    // of the last force evaluation
  // Steps in a row, up to the last, whose deepest overlap lay beyond
  // guards.max_overlap: what the guard's hold is measured against.
  std::uint64_t overlap_beyond_steps = 0;

  StepWorkspace work;  // not saved
};

// Bytes that the state holds (capacities), for the memory figures of `bench`.
inline std::size_t state_bytes(const State& s) {
  auto held = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  const StepWorkspace& w = s.work;
  return s.particles.bytes() + s.neighbors.bytes() + held(s.loads) + w.spring_carry.bytes() + w.grid.bytes() +
         held(w.poses) + held(w.cull_budget) + held(w.cull_angle) + held(w.cull_slack) + held(w.culled_last) +
         held(w.tile_cull_floor) + held(w.tile_culled_last) + held(w.block_cull_floor) + held(w.block_diagnostics) +
         held(w.block_loads) + held(w.block_new_sets) + held(w.pair_block_done) + held(w.run_claimed);
}

}  // namespace blendem
