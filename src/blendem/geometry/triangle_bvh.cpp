#include "blendem/geometry/triangle_bvh.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace blendem {
namespace {

constexpr std::uint32_t kLeafSize = 4;

Vec3 min3(Vec3 a, Vec3 b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
Vec3 max3(Vec3 a, Vec3 b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }

double box_distance2(Vec3 p, Vec3 lo, Vec3 hi) {
  const double dx = std::max({lo.x - p.x, 0.0, p.x - hi.x});
  const double dy = std::max({lo.y - p.y, 0.0, p.y - hi.y});
  const double dz = std::max({lo.z - p.z, 0.0, p.z - hi.z});
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

double point_triangle_distance2(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm2(ap);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm2(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm2(ap - (d1 / (d1 - d3)) * ab);
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm2(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm2(ap - (d2 / (d2 - d6)) * ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return norm2(bp - ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b));
  const double denom = 1.0 / (va + vb + vc);
  return norm2(ap - (vb * denom) * ab - (vc * denom) * ac);
}

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) {
  triangles_.reserve(mesh.faces.size());
  std::vector<Vec3> centroids;
  for (const auto& f : mesh.faces) {
    triangles_.push_back({mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]});
    centroids.push_back((1.0 / 3) * (triangles_.back()[0] + triangles_.back()[1] + triangles_.back()[2]));
  }
  nodes_.reserve(2 * triangles_.size() / kLeafSize + 2);
  if (!triangles_.empty()) build(0, static_cast<std::uint32_t>(triangles_.size()), centroids);
}

std::uint32_t TriangleBvh::build(std::uint32_t first, std::uint32_t count, std::vector<Vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = triangles_[first][0], hi = lo, clo = centroids[first], chi = clo;
  for (std::uint32_t t = first; t < first + count; ++t) {
    for (const Vec3& v : triangles_[t]) lo = min3(lo, v), hi = max3(hi, v);
    clo = min3(clo, centroids[t]), chi = max3(chi, centroids[t]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Median split along the longest extent of the centroids.
  const Vec3 ext = chi - clo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  auto key = [axis](const Vec3& c) { return axis == 0 ? c.x : axis == 1 ? c.y : c.z; };
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), first);
  const std::uint32_t half = count / 2;
  std::nth_element(order.begin(), order.begin() + half, order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key(centroids[a]) < key(centroids[b]); });
  std::vector<std::array<Vec3, 3>> tris(count);
  std::vector<Vec3> cents(count);
  for (std::uint32_t k = 0; k < count; ++k) tris[k] = triangles_[order[k]], cents[k] = centroids[order[k]];
  std::copy(tris.begin(), tris.end(), triangles_.begin() + first);
  std::copy(cents.begin(), cents.end(), centroids.begin() + first);
  const std::uint32_t left = build(first, half, centroids);
  const std::uint32_t right = build(first + half, count - half, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

double TriangleBvh::distance2(Vec3 p) const {
  double best = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return best;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (box_distance2(p, n.lo, n.hi) >= best) continue;
    if (n.count > 0) {
      for (std::uint32_t t = n.first; t < n.first + n.count; ++t)
        best = std::min(best, point_triangle_distance2(p, triangles_[t][0], triangles_[t][1], triangles_[t][2]));
      continue;
    }
    // Nearer child last, so that it is visited first.
    const Node &l = nodes_[n.left], &r = nodes_[n.right];
    const double dl = box_distance2(p, l.lo, l.hi), dr = box_distance2(p, r.lo, r.hi);
    if (dl < dr) {
      stack[top++] = n.right;
      stack[top++] = n.left;
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return best;
}

}  // namespace blendem
