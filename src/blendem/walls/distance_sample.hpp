#pragma once
#include "blendem/core/vec3.hpp"

namespace blendem {

// What every wall shape answers at a point (body frame).
struct DistanceSample {
  double distance = 0;  // m, signed: positive on the free side
  Vec3 gradient;        // ∇φ; unit length for analytic shapes, nearly so for grids
};

}  // namespace blendem
