#pragma once
// Building bodies from analytic shapes.
#include <string>
#include <vector>

#include "blendem/integrate/model.hpp"

namespace blendem {

Shape half_space(Vec3 point, Vec3 normal);
Shape cylinder_interior(Vec3 axis_point, Vec3 axis, double radius);
Shape cylinder_exterior(Vec3 axis_point, Vec3 axis, double radius);
Shape capsule(Vec3 a, Vec3 b, double radius);
// The six inward half-spaces of a closed box [lo, hi]: particles live inside.
std::vector<Shape> box_interior(Vec3 lo, Vec3 hi);

// Appends a body made of `shapes` and returns its index. Bounds are what the
// caller gives (m, world frame at rest). Call Model::build_contact_laws after.
unsigned add_body(Model& model, std::string name, const std::vector<Shape>& shapes, Vec3 bounds_min,
                  Vec3 bounds_max);

}  // namespace blendem
