#pragma once
// Mesh → signed distance field. OpenVDB computes the narrow band (exact
// distances to the nearest triangle, sign from its inside/outside
// classification); blendem bakes that band into its flat SdfGrid.
#include <string>

#include "blendem/geometry/triangle_mesh.hpp"
#include "blendem/walls/sdf_grid.hpp"

namespace blendem {

// Which side of a closed mesh the particles live on: outside a blade, inside a
// casing. The baked φ is positive there.
enum class FreeSide { outside, inside };

struct SdfBakeSettings {
  double spacing = 0;  // m, grid spacing
  double band = 0;     // m, φ is exact from the surface this far into free space (≥ the largest radius)
  FreeSide free_side = FreeSide::outside;
};

// Throws std::invalid_argument for settings that cannot work (spacing ≤ 0, a
// band narrower than two cells, a grid of more than 2³¹ bricks).
SdfGrid bake_sdf(const TriangleMesh& mesh, const SdfBakeSettings& settings);

// Writes the same field as an OpenVDB level set (.vdb) for viewing, with
// OpenVDB's sign: negative inside the mesh.
void export_vdb(const TriangleMesh& mesh, const SdfBakeSettings& settings, const std::string& path);

}  // namespace blendem
