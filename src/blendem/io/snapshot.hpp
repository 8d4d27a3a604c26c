#pragma once
// Particle snapshots in blendem's binary format (docs/FORMATS.md): a header and
// then one array per property, all in stable id order, little-endian.
#include <string>

#include "blendem/integrate/state.hpp"

namespace blendem {

inline constexpr char kSnapshotMagic[8] = {'B', 'L', 'N', 'D', 'S', 'N', 'A', 'P'};
// Version 1: the arrays up to radius. Version 2 adds each bead's type
// (uint16) after them, written only when the beads are of several types.
inline constexpr std::uint32_t kSnapshotVersion = 2;

void write_snapshot(const std::string& path, const State& state);

struct Snapshot {
  double time = 0;
  std::uint64_t step = 0;
  std::vector<std::uint32_t> id;
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<double> radius;
  std::vector<std::uint16_t> type;  // the material table's index, by id (all 0 in a version 1 file)
};

// Reads a snapshot; throws InputError naming the file when it is not one.
Snapshot read_snapshot(const std::string& path);

}  // namespace blendem
