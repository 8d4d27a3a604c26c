#pragma once
// Exact distance from a point to the nearest triangle of a mesh, through a
// bounding-volume hierarchy. Used when baking a grid: OpenVDB's band values
// away from the surface are upper bounds found from neighbouring voxels'
// triangles, and the contact needs the true distance.
#include <cstdint>
#include <vector>

#include "blendem/geometry/triangle_mesh.hpp"

namespace blendem {

class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh);
  // Squared distance (m²) from p to the nearest point of the mesh.
  double distance2(Vec3 p) const;

 private:
  struct Node {
    Vec3 lo, hi;
    std::uint32_t first = 0, count = 0;  // leaf: triangles [first, first + count); inner: count = 0
    std::uint32_t left = 0, right = 0;
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count, std::vector<Vec3>& centroids);
  std::vector<Node> nodes_;
  std::vector<std::array<Vec3, 3>> triangles_;  // in leaf order
};

// Squared distance from p to the triangle (a, b, c) (Ericson, Real-Time
// Collision Detection, §5.1.5).
double point_triangle_distance2(Vec3 p, Vec3 a, Vec3 b, Vec3 c);

}  // namespace blendem
