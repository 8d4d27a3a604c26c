#include "blendem/geometry/sdf_bake.hpp"

#include "blendem/geometry/triangle_bvh.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace blendem {
namespace {

constexpr float kMaterialBandCells = 3;  // inside the walls only the sign matters

// Hands OpenVDB the mesh in index space (coordinates / spacing), in double.
struct MeshAdapter {
  const TriangleMesh& mesh;
  double inv_spacing;
  std::size_t polygonCount() const { return mesh.faces.size(); }
  std::size_t pointCount() const { return mesh.vertices.size(); }
  std::size_t vertexCount(std::size_t) const { return 3; }
  void getIndexSpacePoint(std::size_t n, std::size_t v, openvdb::Vec3d& pos) const {
    const Vec3 p = mesh.vertices[mesh.faces[n][v]];
    pos = openvdb::Vec3d(p.x * inv_spacing, p.y * inv_spacing, p.z * inv_spacing);
  }
};

void check(const SdfBakeSettings& s) {
  if (!(s.spacing > 0)) throw std::invalid_argument("the grid spacing must be positive");
  if (!(s.band >= 2 * s.spacing)) throw std::invalid_argument("the band must be at least two grid cells wide");
}

float free_band_cells(const SdfBakeSettings& s) { return static_cast<float>(std::ceil(s.band / s.spacing) + 1); }

// OpenVDB's φ is negative inside the mesh; blendem's is negative in wall material.
openvdb::FloatGrid::Ptr level_set(const TriangleMesh& mesh, const SdfBakeSettings& s) {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
  check(s);
  const float free_cells = free_band_cells(s);
  const bool inside = s.free_side == FreeSide::inside;
  const auto transform = openvdb::math::Transform::createLinearTransform(s.spacing);
  // No renormalisation: it smooths values near sharp features, and the
  // contact needs the exact distances.
  return openvdb::tools::meshToVolume<openvdb::FloatGrid>(
      MeshAdapter{mesh, 1.0 / s.spacing}, *transform, inside ? kMaterialBandCells : free_cells,
      inside ? free_cells : kMaterialBandCells, openvdb::tools::DISABLE_RENORMALIZATION);
}

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

SdfGrid bake_sdf(const TriangleMesh& mesh, const SdfBakeSettings& s) {
  const openvdb::FloatGrid::Ptr vdb = level_set(mesh, s);
  const float sign = s.free_side == FreeSide::inside ? -1.f : 1.f;
  const openvdb::CoordBBox box = vdb->evalActiveVoxelBoundingBox();
  if (box.empty()) throw std::invalid_argument("the mesh gives an empty distance field (is it smaller than a cell?)");
  // Bricks line up with OpenVDB's 8³ leaves; one spare brick on every side.
  int lo[3], count[3];
  std::int64_t total = 1;
  for (int a = 0; a < 3; ++a) {
    lo[a] = (floor_div(box.min()[a], kBrickCells) - 1) * kBrickCells;
    count[a] = floor_div(box.max()[a], kBrickCells) - lo[a] / kBrickCells + 2;
    total *= count[a];
  }
  if (total > std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument("the grid would have more than 2³¹ bricks; use a coarser spacing");

  SdfGrid g;
  g.spacing = s.spacing;
  g.origin = {lo[0] * s.spacing, lo[1] * s.spacing, lo[2] * s.spacing};
  for (int a = 0; a < 3; ++a) g.bricks[a] = count[a];
  const double free_value = free_band_cells(s) * s.spacing, material_value = -kMaterialBandCells * s.spacing;
  g.free_value = free_value;
  g.material_value = material_value;
  g.beyond_value = s.free_side == FreeSide::inside ? material_value : free_value;
  g.brick_index.assign(static_cast<std::size_t>(total), 0);

  // Number the bricks that hold a leaf, in index order, so that the result
  // does not depend on the thread count.
  const auto accessor = vdb->getConstAccessor();
  std::int32_t stored = 0;
  for (std::int64_t b = 0; b < total; ++b) {
    const int bx = static_cast<int>(b % count[0]), by = static_cast<int>(b / count[0] % count[1]);
    const int bz = static_cast<int>(b / count[0] / count[1]);
    const openvdb::Coord corner(lo[0] + bx * kBrickCells, lo[1] + by * kBrickCells, lo[2] + bz * kBrickCells);
    if (vdb->tree().probeConstLeaf(corner)) {
      g.brick_index[b] = stored++;
    } else {
      const float v = sign * accessor.getValue(corner.offsetBy(kBrickCells / 2));
      g.brick_index[b] = v < 0 ? kMaterialTile : kFreeTile;
    }
  }
  g.values.resize(static_cast<std::size_t>(stored) * kBrickValues);
  // OpenVDB gives the band and the sign; the magnitude is recomputed exactly,
  // because OpenVDB grows its band from neighbouring voxels' triangles and
  // overestimates φ a cell or two from the surface.
  const TriangleBvh bvh(mesh);
#pragma omp parallel
  {
    auto acc = vdb->getConstAccessor();  // accessors cache; one per thread
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t b = 0; b < total; ++b) {
      const std::int32_t k = g.brick_index[b];
      if (k < 0) continue;
      const int bx = static_cast<int>(b % count[0]), by = static_cast<int>(b / count[0] % count[1]);
      const int bz = static_cast<int>(b / count[0] / count[1]);
      float* out = g.values.data() + static_cast<std::size_t>(k) * kBrickValues;
      for (int z = 0; z < kBrickNodes; ++z)
        for (int y = 0; y < kBrickNodes; ++y)
          for (int x = 0; x < kBrickNodes; ++x) {
            const openvdb::Coord c(lo[0] + bx * kBrickCells + x, lo[1] + by * kBrickCells + y,
                                   lo[2] + bz * kBrickCells + z);
            const Vec3 r{c.x() * s.spacing, c.y() * s.spacing, c.z() * s.spacing};
            const float magnitude = static_cast<float>(std::sqrt(bvh.distance2(r)));
            *out++ = sign * (acc.getValue(c) < 0 ? -magnitude : magnitude);
          }
    }
  }
  return g;
}

void export_vdb(const TriangleMesh& mesh, const SdfBakeSettings& s, const std::string& path) {
  openvdb::FloatGrid::Ptr vdb = level_set(mesh, s);
  vdb->setGridClass(openvdb::GRID_LEVEL_SET);
  vdb->setName("phi");  // OpenVDB's sign: negative inside the mesh, whichever side is free
  openvdb::io::File file(path);
  try {
    file.write({vdb});
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write the VDB file: " + e.what());
  }
  file.close();
}

}  // namespace blendem
