#include "blendem/perf/reference_bed.hpp"

#include <cmath>
#include <filesystem>
#include <utility>

#include "blendem/fill/lattice.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/snapshot.hpp"
#include "blendem/particles/spawn.hpp"
#include "blendem/walls/shape_builders.hpp"

namespace blendem {

namespace {
constexpr double kSpacing = 1.65e-3, kHeight = 82.5e-3, kJitter = 0.07e-3;
}

bool read_settled(const std::string& cache, ParticleStore& p) {
  if (!std::filesystem::exists(cache)) return false;
  const Snapshot s = read_snapshot(cache);
  if (s.id.size() != p.size()) return false;
  for (std::size_t k = 0; k < s.id.size(); ++k) {
    p.position[s.id[k]] = s.position[k];
    p.velocity[s.id[k]] = s.velocity[k];
    p.angular_velocity[s.id[k]] = s.angular_velocity[k];
  }
  return true;
}

void keep_settled(const std::string& cache_dir, const std::string& cache, State& state) {
  std::filesystem::create_directories(cache_dir);
  write_snapshot(cache, state);
  State settled;
  settled.particles = state.particles;
  state = std::move(settled);
}

ReferenceBed reference_bed_unsettled(std::size_t particles) {
  ReferenceBed bed;
  const double layers = std::floor(kHeight / kSpacing);  // 50
  const double per_side = std::ceil(std::sqrt(static_cast<double>(particles) / layers));
  // 45 columns of 1.65 mm in the peers' 75 mm box: the lattice plus 0.75 mm.
  bed.box_side = per_side * kSpacing + 0.75e-3;
  Material m;  // Table 1
  Model& model = bed.model;
  model.materials.materials = {m};
  const Vec3 lo{0, 0, 0}, hi{bed.box_side, 1.5 * kHeight, bed.box_side};
  const unsigned box = add_body(model, "box", box_interior(lo, hi), lo, hi);
  model.bodies[box].is_container = true;
  model.domain_min = lo - Vec3{0.003, 0.003, 0.003};
  model.domain_max = hi + Vec3{0.003, 0.003, 0.003};
  model.neighbor.skin = 0.1 * m.diameter;
  model.build_contact_laws();
  const double first = 0.5 * kSpacing;
  const double last = first + (per_side - 1) * kSpacing;
  LatticeSpec lattice{{first, first, first}, {last, kHeight, last}, kSpacing, kJitter, particles, 42};
  add_particles(bed.state.particles, model.materials, 0, lattice_positions(lattice));
  return bed;
}

ReferenceBed reference_bed(std::size_t particles, const std::string& cache_dir, void (*log)(const std::string&)) {
  ReferenceBed bed = reference_bed_unsettled(particles);
  const std::string cache =
      (std::filesystem::path(cache_dir) / ("bed_" + std::to_string(particles) + "_v2.snap")).string();
  if (read_settled(cache, bed.state.particles)) {
    log("settled bed of " + std::to_string(particles) + " beads read from " + cache);
    return bed;
  }
  log("settling a bed of " + std::to_string(particles) + " beads once (cached in " + cache_dir + ")");
  // Settling only has to reach rest; a lower restitution and twice the time
  // step (still half the criterion of Eq. 15) get there in a quarter the time.
  Model settling = bed.model;
  settling.time_step = 2e-5;
  settling.materials.materials[0].restitution = 0.3;
  settling.bodies[0].restitution = 0.3;
  settling.build_contact_laws();
  initialize(settling, bed.state);
  // At rest for a benchmark: root-mean-square speed below 5 mm/s (a few beads
  // at the surface may still rattle), after the lattice has had time to fall.
  const double n = static_cast<double>(bed.state.particles.size());
  const double rest_energy = 0.5 * bed.model.materials.materials[0].mass() * 0.005 * 0.005 * n;
  while (bed.state.time < 0.06 || (bed.state.time < 0.15 && kinetic_energy(bed.state) > rest_energy))
    advance(settling, bed.state, 100);
  log("settled after " + std::to_string(bed.state.time) + " s, max speed " +
      std::to_string(bed.state.diagnostics.max_speed) + " m/s");
  keep_settled(cache_dir, cache, bed.state);
  return bed;
}

}  // namespace blendem
