#include "blendem/walls/shape_builders.hpp"

#include <stdexcept>
#include <string>

#include "blendem/particles/particle_store.hpp"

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

unsigned add_body(Model& model, std::string name, const std::vector<Shape>& shapes, Vec3 bounds_min,
                  Vec3 bounds_max) {
  if (model.shapes.size() + shapes.size() > kMaxWallShapes)
    throw std::invalid_argument("more than " + std::to_string(kMaxWallShapes) + " wall shapes");
  Body body;
  body.name = std::move(name);
  body.first_shape = static_cast<unsigned>(model.shapes.size());
  body.shape_count = static_cast<unsigned>(shapes.size());
  body.bounds_min = bounds_min;
  body.bounds_max = bounds_max;
  model.shapes.insert(model.shapes.end(), shapes.begin(), shapes.end());
  model.bodies.push_back(body);
  return static_cast<unsigned>(model.bodies.size() - 1);
}

}  // namespace blendem
