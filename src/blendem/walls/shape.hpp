#pragma once
// Analytic wall shapes answering the SDF interface: a signed distance φ (m,
// positive on the free side where particles live, negative inside wall
// material) and its gradient, both in the body frame. A plain tagged struct
// with a switch, not a class hierarchy, so the same code runs on a device.
#include <cstdint>

#include "blendem/core/host_device.hpp"
#include "blendem/core/vec3.hpp"
#include "blendem/walls/distance_sample.hpp"
#include "blendem/walls/sdf_grid.hpp"

namespace blendem {

enum class ShapeKind : std::uint8_t {
  half_space,         // free side is where (r − point)·normal > 0
  cylinder_interior,  // infinite cylinder; particles inside (a drum, a trough)
  cylinder_exterior,  // infinite solid cylinder; particles outside (a shaft)
  capsule,            // solid segment a–b swept by radius; particles outside
  grid,               // a baked SDF, Model::grids[grid] (from a mesh)
};

struct Shape {
  ShapeKind kind = ShapeKind::half_space;
  Vec3 point;      // m: plane point, a point on the cylinder axis, capsule end a
  Vec3 direction;  // unit: plane normal, cylinder axis; capsule: end b (m)
  double radius = 0;  // m: cylinder or capsule radius
  std::uint32_t grid = 0;  // grid: index into the model's grid views
};

BLENDEM_HD inline DistanceSample sample_shape(const Shape& s, const SdfGridView* grids, Vec3 r_body) {
  switch (s.kind) {
    case ShapeKind::grid:
      return sample_grid(grids[s.grid], r_body);
    case ShapeKind::half_space:
      return {dot(r_body - s.point, s.direction), s.direction};
    case ShapeKind::cylinder_interior:
    case ShapeKind::cylinder_exterior: {
      const Vec3 d = r_body - s.point;
      const Vec3 radial = d - dot(d, s.direction) * s.direction;
      const double rho = norm(radial);
      // On the axis itself any radial direction is as good; pick one that is
      // normal to the axis so that the answer stays finite.
      Vec3 unit = rho > 0 ? (1.0 / rho) * radial
                          : (std::fabs(s.direction.x) < 0.9 ? cross(s.direction, Vec3{1, 0, 0})
                                                            : cross(s.direction, Vec3{0, 1, 0}));
      if (rho == 0) unit = (1.0 / norm(unit)) * unit;
      if (s.kind == ShapeKind::cylinder_interior) return {s.radius - rho, -unit};
      return {rho - s.radius, unit};
    }
    case ShapeKind::capsule: {
      const Vec3 a = s.point, b = s.direction;
      const Vec3 ab = b - a;
      const double len2 = norm2(ab);
      double t = len2 > 0 ? dot(r_body - a, ab) / len2 : 0.0;
      t = t < 0 ? 0 : (t > 1 ? 1 : t);
      const Vec3 d = r_body - (a + t * ab);
      const double dist = norm(d);
      const Vec3 unit = dist > 0 ? (1.0 / dist) * d : Vec3{0, 1, 0};
      return {dist - s.radius, unit};
    }
  }
  return {};
}

}  // namespace blendem
