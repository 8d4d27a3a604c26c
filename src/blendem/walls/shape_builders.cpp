#include "blendem/walls/shape_builders.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace blendem {
namespace {
Vec3 unit(Vec3 v, const char* what) {
  const double len = norm(v);
  if (!(len > 0)) throw std::invalid_argument(std::string(what) + " must be a non-zero vector");
  return (1.0 / len) * v;
}
}  // namespace

Shape half_space(Vec3 point, Vec3 normal) { return {ShapeKind::half_space, point, unit(normal, "normal"), 0}; }
Shape cylinder_interior(Vec3 axis_point, Vec3 axis, double radius) {
  return {ShapeKind::cylinder_interior, axis_point, unit(axis, "axis"), radius};
}
Shape cylinder_exterior(Vec3 axis_point, Vec3 axis, double radius) {
  return {ShapeKind::cylinder_exterior, axis_point, unit(axis, "axis"), radius};
}
Shape capsule(Vec3 a, Vec3 b, double radius) { return {ShapeKind::capsule, a, b, radius}; }

Shape rod(Vec3 a, Vec3 b, double radius) {
  const Vec3 axis = unit(b - a, "a rod's b - a");
  Shape s{ShapeKind::rod, a, b, radius};
  // Each end disc reaches radius·√(1 − u_c²) along axis c.
  const auto half = [&](double u) { return radius * std::sqrt(std::max(0.0, 1 - u * u)); };
  const Vec3 h{half(axis.x), half(axis.y), half(axis.z)};
  s.bounded = true;
  s.lo = {std::min(a.x, b.x) - h.x, std::min(a.y, b.y) - h.y, std::min(a.z, b.z) - h.z};
  s.hi = {std::max(a.x, b.x) + h.x, std::max(a.y, b.y) + h.y, std::max(a.z, b.z) + h.z};
  return s;
}

std::vector<Shape> box_interior(Vec3 lo, Vec3 hi) {
  return {half_space(lo, {1, 0, 0}),  half_space(hi, {-1, 0, 0}), half_space(lo, {0, 1, 0}),
          half_space(hi, {0, -1, 0}), half_space(lo, {0, 0, 1}),  half_space(hi, {0, 0, -1})};
}

}  // namespace blendem
