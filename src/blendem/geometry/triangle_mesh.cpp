#include "blendem/geometry/triangle_mesh.hpp"

#include <algorithm>
#include <limits>
#include <unordered_map>

namespace blendem {

Vec3 TriangleMesh::bounds_min() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf};
  for (const Vec3& v : vertices) lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
  return lo;
}

Vec3 TriangleMesh::bounds_max() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 hi{-inf, -inf, -inf};
  for (const Vec3& v : vertices) hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
  return hi;
}

double TriangleMesh::volume() const {
  // Divergence theorem: the sum of the signed tetrahedra to the origin.
  double six_v = 0;
  for (const auto& f : faces) six_v += dot(vertices[f[0]], cross(vertices[f[1]], vertices[f[2]]));
  return six_v / 6.0;
}

double TriangleMesh::area() const {
  double a = 0;
  for (const auto& f : faces) a += 0.5 * norm(cross(vertices[f[1]] - vertices[f[0]], vertices[f[2]] - vertices[f[0]]));
  return a;
}

MeshReport inspect_mesh(const TriangleMesh& mesh, double degenerate_area) {
  MeshReport report;
  // Each directed edge a→b; a closed, consistently oriented mesh has every
  // directed edge exactly once and its reverse exactly once.
  struct EdgeUse {
    int forward = 0, backward = 0;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(mesh.faces.size() * 2);
  for (const auto& f : mesh.faces) {
    const Vec3 n = cross(mesh.vertices[f[1]] - mesh.vertices[f[0]], mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || 0.5 * norm(n) <= degenerate_area) {
      ++report.degenerate_faces;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = f[k], b = f[(k + 1) % 3];
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      EdgeUse& use = edges[key];
      (a < b ? use.forward : use.backward)++;
    }
  }
  for (const auto& [key, use] : edges) {
    const int total = use.forward + use.backward;
    if (total == 1) ++report.boundary_edges;
    else if (total > 2) ++report.non_manifold_edges;
    else if (use.forward != 1) ++report.inconsistent_edges;
  }
  report.inside_out = report.boundary_edges == 0 && report.inconsistent_edges == 0 && mesh.volume() < 0;
  return report;
}

}  // namespace blendem
