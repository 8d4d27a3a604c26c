#pragma once
// The analytic wall shapes by what they are (a body is made of them: Model's add_body).
#include <string>
#include <vector>

#include "blendem/walls/shape.hpp"

namespace blendem {

Shape half_space(Vec3 point, Vec3 normal);
Shape cylinder_interior(Vec3 axis_point, Vec3 axis, double radius);
Shape cylinder_exterior(Vec3 axis_point, Vec3 axis, double radius);
Shape capsule(Vec3 a, Vec3 b, double radius);
// A solid cylinder from a to b with flat ends (a rod of a blade), bounded by its box.
Shape rod(Vec3 a, Vec3 b, double radius);
// The six inward half-spaces of a closed box [lo, hi]: particles live inside.
std::vector<Shape> box_interior(Vec3 lo, Vec3 hi);

}  // namespace blendem
