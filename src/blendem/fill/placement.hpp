#pragma once
// Initial placement of a case's particles: a jittered lattice in a region,
// keeping only the sites where a bead fits between the walls.
#include <cstdint>
#include <string>
#include <vector>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"
#include "blendem/particles/size_distribution.hpp"

namespace blendem {

// Where a group of beads starts in the bed ([[particles]] start).
enum class GroupStart {
  random,           // spread at random through the bed
  bottom, top,      // a layer at the bed's bottom or top (along gravity)
  low_x, high_x,    // a side of the bed, by x
  low_z, high_z,    // a side of the bed, by z
  box,              // a lattice of its own in [box_min, box_max], lowest first
};

// The words of the case file for each start, in the enum's order.
inline constexpr const char* kGroupStartNames[] = {"random", "bottom", "top",   "low_x",
                                                   "high_x", "low_z",  "high_z", "box"};
inline const char* start_name(GroupStart s) { return kGroupStartNames[static_cast<int>(s)]; }
// The axis a layered start lies along: 0 height, 1 x, 2 z; −1 for random and box.
inline int layer_axis(GroupStart s) {
  switch (s) {
    case GroupStart::bottom:
    case GroupStart::top: return 0;
    case GroupStart::low_x:
    case GroupStart::high_x: return 1;
    case GroupStart::low_z:
    case GroupStart::high_z: return 2;
    default: return -1;
  }
}

// One group of beads: a material (its type) and a size, with where it starts.
struct ParticleGroup {
  std::string name;
  unsigned type = 0;  // its index in the material table
  std::size_t count = 0;
  bool sized = false;  // with a size distribution; else the type's diameter
  SizeDistribution size;
  GroupStart start = GroupStart::random;
  Vec3 box_min, box_max;  // m, start = box: the group fills it on a lattice of its own
  double box_spacing = 0;  // m, that lattice's (0: 1.1 × the group's largest bead)
  double box_jitter = -1;  // m, its jitter (< 0: the common lattice's)
  Vec3 initial_velocity;  // m/s
  // Its smallest and largest bead; `diameter`: its type's, without a distribution.
  double smallest(double diameter) const { return sized ? size.smallest() : diameter; }
  double largest(double diameter) const { return sized ? size.largest() : diameter; }
};

struct ParticleSpec {
  std::size_t count = 1000;
  Vec3 region_min, region_max;  // m, where the lattice of centres is laid
  double spacing = 0;           // m, lattice spacing (default 1.1·d): nearest neighbours' distance
  bool fcc = false;             // face-centred cubic (denser) instead of simple cubic
  double jitter = 0;            // m, random displacement (default 0.05·d)
  std::uint64_t seed = 1;
  Vec3 initial_velocity;        // m/s
  // The beads' sizes (particles/size_distribution.hpp), drawn with `seed`
  // when they are placed; without: the material's diameter.
  bool sized = false;
  SizeDistribution size;
  // [[particles]] groups, placed on one lattice laid for the largest bead
  // (count is their sum); empty: one group of type 0, as above.
  std::vector<ParticleGroup> groups;
};

// Each bead's diameter in the order the sites are filled (empty without a
// distribution): drawn only here, so that checking a case never holds them.
std::vector<double> bead_diameters(const ParticleSpec& spec);
// A group's diameters (empty without a distribution), drawn with the spec's
// seed and the group's index.
std::vector<double> group_diameters(const ParticleSpec& spec, std::size_t group);

// A placement region of more lattice sites than this is refused (at 1.1·d
// spacing, 10× the sites of the paper's mixer at d = 1.5 mm): a region of
// metres around one bead once built a lattice of 10⁹ sites and failed in
// std::bad_alloc.
inline constexpr std::uint64_t kMaxLatticeSites = 200'000'000;

// Places spec.count beads of material 0 (of bead_diameters(spec)), or the
// groups' beads, each of its type. Throws std::runtime_error naming how many
// fit when the region is too small.
State place_particles(const Model& model, const ParticleSpec& spec);

}  // namespace blendem
