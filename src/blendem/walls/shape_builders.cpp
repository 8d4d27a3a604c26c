#include "blendem/walls/shape_builders.hpp"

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

std::vector<Shape> box_interior(Vec3 lo, Vec3 hi) {
  return {half_space(lo, {1, 0, 0}),  half_space(hi, {-1, 0, 0}), half_space(lo, {0, 1, 0}),
          half_space(hi, {0, -1, 0}), half_space(lo, {0, 0, 1}),  half_space(hi, {0, 0, -1})};
}

}  // namespace blendem
