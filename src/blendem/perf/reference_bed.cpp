#include "blendem/perf/reference_bed.hpp"

#include <cmath>
#include <filesystem>
#include <utility>

#include "blendem/fill/lattice.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/snapshot.hpp"
#include "blendem/particles/size_distribution.hpp"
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

ReferenceBed reference_bed_unsettled(std::size_t particles, bool bidisperse) {
  ReferenceBed bed;
  const double spacing = bidisperse ? 2 * kSpacing : kSpacing;
  const double layers = std::floor(kHeight / spacing);  // 50 (25 for the bidisperse bed's large beads)
  const double per_side = std::ceil(std::sqrt(static_cast<double>(particles) / layers));
  // 45 columns of 1.65 mm in the peers' 75 mm box: the lattice plus 0.75 mm.
  bed.box_side = per_side * spacing + (bidisperse ? 1.5e-3 : 0.75e-3);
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
  const double first = 0.5 * spacing;
  const double last = first + (per_side - 1) * spacing;
  LatticeSpec lattice{{first, first, first}, {last, kHeight, last}, spacing, kJitter, particles, 42};
  const std::vector<Vec3> sites = lattice_positions(lattice);
  std::vector<double> diameters;
  if (bidisperse) {
    SizeDistribution two;  // 1.5 and 3 mm: equal mass in the two classes
    two.kind = SizeKind::sieve;
    two.sieve_edges = {m.diameter, m.diameter * (1 + 1e-9), 2 * m.diameter, 2 * m.diameter * (1 + 1e-9)};
    two.sieve_mass_fractions = {0.5, 0, 0.5};
    diameters = sample_diameters(two, sites.size(), 42);
    for (double& d : diameters) d = d < 1.5 * m.diameter ? m.diameter : 2 * m.diameter;  // the classes' own sizes
  }
  add_particles(bed.state.particles, model.materials, 0, sites, diameters);
  return bed;
}

ReferenceBed reference_bed(std::size_t particles, const std::string& cache_dir, void (*log)(const std::string&),
                           bool bidisperse) {
  ReferenceBed bed = reference_bed_unsettled(particles, bidisperse);
  const std::string cache = (std::filesystem::path(cache_dir) /
                             ((bidisperse ? "bed_1to2_" : "bed_") + std::to_string(particles) + "_v2.snap"))
                                .string();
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
  // The bidisperse bed falls from a lattice twice as coarse: longer.
  const double longest = bidisperse ? 0.4 : 0.15;
  while (bed.state.time < 0.06 || (bed.state.time < longest && kinetic_energy(bed.state) > rest_energy))
    advance(settling, bed.state, 100);
  log("settled after " + std::to_string(bed.state.time) + " s, max speed " +
      std::to_string(bed.state.diagnostics.max_speed) + " m/s");
  keep_settled(cache_dir, cache, bed.state);
  return bed;
}

}  // namespace blendem
