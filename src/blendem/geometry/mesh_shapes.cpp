#include "blendem/geometry/mesh_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "blendem/core/constants.hpp"

namespace blendem {
namespace {

using Face = std::array<std::uint32_t, 3>;

std::uint32_t add_vertex(TriangleMesh& m, Vec3 v) {
  m.vertices.push_back(v);
  return static_cast<std::uint32_t>(m.vertices.size() - 1);
}

void flip_if_inside_out(TriangleMesh& m) {
  if (m.volume() >= 0) return;
  for (Face& f : m.faces) std::swap(f[1], f[2]);
}

// Rings of vertices (each ring one copy of a closed convex section) joined
// side by side, then closed by a fan at the first and the last ring.
TriangleMesh tube(const std::vector<std::vector<Vec3>>& rings) {
  TriangleMesh m;
  const std::size_t n = rings.front().size();
  for (const auto& ring : rings)
    for (const Vec3& v : ring) add_vertex(m, v);
  auto at = [n](std::size_t j, std::size_t k) { return static_cast<std::uint32_t>(j * n + k % n); };
  for (std::size_t j = 0; j + 1 < rings.size(); ++j)
    for (std::size_t k = 0; k < n; ++k) {
      m.faces.push_back({at(j, k), at(j, k + 1), at(j + 1, k + 1)});
      m.faces.push_back({at(j, k), at(j + 1, k + 1), at(j + 1, k)});
    }
  for (std::size_t end : {std::size_t{0}, rings.size() - 1}) {
    Vec3 c;
    for (const Vec3& v : rings[end]) c += v;
    const std::uint32_t centre = add_vertex(m, (1.0 / n) * c);
    for (std::size_t k = 0; k < n; ++k)
      m.faces.push_back(end == 0 ? Face{centre, at(end, k + 1), at(end, k)} : Face{centre, at(end, k), at(end, k + 1)});
  }
  flip_if_inside_out(m);
  return m;
}

}  // namespace

TriangleMesh extrude_convex(const std::vector<Point2>& profile, double z0, double z1) {
  if (profile.size() < 3 || !(z1 > z0)) throw std::invalid_argument("extrude_convex: bad profile or z range");
  std::vector<std::vector<Vec3>> rings(2);
  for (const Point2& p : profile) {
    rings[0].push_back({p.u, p.v, z0});
    rings[1].push_back({p.u, p.v, z1});
  }
  return tube(rings);
}

TriangleMesh box_mesh(Vec3 lo, Vec3 hi) {
  return extrude_convex({{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}}, lo.z, hi.z);
}

TriangleMesh cylinder_mesh(Vec3 a, Vec3 b, double radius, int segments) {
  const Vec3 axis = b - a;
  const Vec3 t = (1.0 / norm(axis)) * axis;
  Vec3 e1 = std::fabs(t.x) < 0.9 ? cross(t, Vec3{1, 0, 0}) : cross(t, Vec3{0, 1, 0});
  e1 = (1.0 / norm(e1)) * e1;
  const Vec3 e2 = cross(t, e1);
  std::vector<std::vector<Vec3>> rings(2);
  for (int k = 0; k < segments; ++k) {
    const double phi = 2 * kPi * k / segments;
    const Vec3 offset = radius * std::cos(phi) * e1 + radius * std::sin(phi) * e2;
    rings[0].push_back(a + offset);
    rings[1].push_back(b + offset);
  }
  return tube(rings);
}

TriangleMesh helical_sweep(const std::vector<Point2>& section, double theta0, double turn, double z0, double lead,
                           int steps) {
  std::vector<std::vector<Vec3>> rings;
  for (int j = 0; j <= steps; ++j) {
    const double dtheta = turn * j / steps;
    const double c = std::cos(theta0 + dtheta), s = std::sin(theta0 + dtheta);
    std::vector<Vec3> ring;
    for (const Point2& p : section) ring.push_back({p.u * c, p.u * s, z0 + lead * dtheta + p.v});
    rings.push_back(std::move(ring));
  }
  return tube(rings);
}

TriangleMesh sphere_mesh(Vec3 centre, double radius, int refinements) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  m.vertices = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& v : m.vertices) v = (1.0 / norm(v)) * v;
  for (int r = 0; r < refinements; ++r) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      const Vec3 v = m.vertices[a] + m.vertices[b];
      const std::uint32_t k = add_vertex(m, (1.0 / norm(v)) * v);
      midpoints.emplace(key, k);
      return k;
    };
    std::vector<Face> faces;
    for (const Face& f : m.faces) {
      const std::uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      faces.insert(faces.end(), {Face{f[0], ab, ca}, Face{f[1], bc, ab}, Face{f[2], ca, bc}, Face{ab, bc, ca}});
    }
    m.faces = std::move(faces);
  }
  for (Vec3& v : m.vertices) v = centre + radius * v;
  flip_if_inside_out(m);
  return m;
}

void append_mesh(TriangleMesh& mesh, const TriangleMesh& part) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const Face& f : part.faces) mesh.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

void translate_mesh(TriangleMesh& mesh, Vec3 offset) {
  for (Vec3& v : mesh.vertices) v += offset;
}

std::vector<Point2> stadium(double u_c, double length, double thickness, int arc_points) {
  const double half_straight = 0.5 * (length - thickness), r = 0.5 * thickness;
  if (half_straight < 0) throw std::invalid_argument("stadium: the length must be at least the thickness");
  std::vector<Point2> out;
  for (int end = 0; end < 2; ++end) {
    const double cu = end == 0 ? u_c + half_straight : u_c - half_straight;
    for (int k = 0; k < arc_points; ++k) {
      const double a = -kPi / 2 + end * kPi + kPi * k / (arc_points - 1);
      out.push_back({cu + r * std::cos(a), r * std::sin(a)});
    }
  }
  return out;
}

}  // namespace blendem
