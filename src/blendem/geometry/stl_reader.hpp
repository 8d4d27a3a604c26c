#pragma once
// STL meshes, ASCII and binary, read into a TriangleMesh with shared vertices,
// and the checks that a wall mesh must pass. Errors are InputError naming the
// file (and the line or triangle).
#include <cstdint>
#include <string>

#include "blendem/geometry/triangle_mesh.hpp"

namespace blendem {

// A mesh file larger than this is refused before it is read (10⁷ binary
// triangles; the reader holds the file and the mesh at once).
inline constexpr std::uintmax_t kMaxMeshFileBytes = 500'000'084;
// A closed mesh whose volume is below this fraction of its size cubed encloses
// nothing (a flat sheet: two copies of one surface back to back).
inline constexpr double kFlatMeshVolume = 1e-9;

// Reads `path`; coordinates are multiplied by `metres_per_unit` (1e-3 for a
// mesh in mm). Vertices with identical coordinates are merged.
TriangleMesh read_stl(const std::string& path, double metres_per_unit);

// Reads and checks a mesh for use as a wall: closed, consistently oriented,
// no degenerate triangles, a volume, a plausible size for its unit. `unit_name` is used
// in the messages.
TriangleMesh load_wall_mesh(const std::string& path, double metres_per_unit, const std::string& unit_name);

}  // namespace blendem
