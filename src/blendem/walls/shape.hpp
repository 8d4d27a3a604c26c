#pragma once
// Analytic wall shapes answering the SDF interface: a signed distance φ (m,
// positive on the free side where particles live, negative inside wall
// material) and its gradient, both in the body frame. A plain tagged struct
// with a switch, not a class hierarchy, so the same code runs on a device.
#include <cmath>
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
  rod,                // solid finite cylinder a–b of radius, flat ends; particles outside
  grid,               // a baked SDF, Model::grids[grid] (from a mesh)
};

struct Shape {
  ShapeKind kind = ShapeKind::half_space;
  Vec3 point;      // m: plane point, a point on the cylinder axis, capsule end a
  Vec3 direction;  // unit: plane normal, cylinder axis; capsule: end b (m)
  double radius = 0;  // m: cylinder or capsule radius
  std::uint32_t grid = 0;  // grid: index into the model's grid views
  // A box that holds the shape's solid (body frame), where `bounded`: a bead
  // farther than its radius from the box cannot touch the shape, so the wall
  // kernel skips it unsampled (a blade of many parts: rods, ribbon grids).
  bool bounded = false;
  Vec3 lo{}, hi{};
};

// How far r_body lies outside a bounded shape's box along one axis (0 within).
BLENDEM_HD inline double beyond_interval(double v, double lo, double hi) {
  const double below = lo - v, beyond = v - hi, m = below > beyond ? below : beyond;
  return m > 0 ? m : 0.0;
}

// Whether r_body is at least `d` > 0 from the box of a bounded shape (never
// for an unbounded one): then φ ≥ d, exactly. One axis decides most tests
// (a blade's rods are thin slabs along the shaft), so each is tried alone first.
BLENDEM_HD inline bool bounds_at_least(const Shape& s, Vec3 r_body, double d) {
  if (!s.bounded) return false;
  const double dz = beyond_interval(r_body.z, s.lo.z, s.hi.z);
  if (dz >= d) return true;
  const double dx = beyond_interval(r_body.x, s.lo.x, s.hi.x);
  if (dx >= d) return true;
  const double dy = beyond_interval(r_body.y, s.lo.y, s.hi.y);
  return dx * dx + dy * dy + dz * dz >= d * d;
}

// Whether a bead centred at r_body, of radius `reach` > 0, cannot touch a
// bounded shape: what sampling would find (φ ≥ reach), unsampled.
BLENDEM_HD inline bool beyond_bounds(const Shape& s, Vec3 r_body, double reach) {
  return bounds_at_least(s, r_body, reach);
}

BLENDEM_HD BLENDEM_FORCE_INLINE inline DistanceSample sample_shape(const Shape& s, const SdfGridView* grids, Vec3 r_body) {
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
    case ShapeKind::rod: {
      // Radial and axial distances from the solid: outside both, the corner's
      // Euclidean distance; inside, the nearer face (exact either way).
      const Vec3 ab = s.direction - s.point;
      const double len = norm(ab);
      const Vec3 u = (1.0 / len) * ab;
      const Vec3 d = r_body - s.point;
      const double t = dot(d, u);
      const Vec3 radial = d - t * u;
      const double rho = norm(radial);
      const Vec3 out_r = rho > 0 ? (1.0 / rho) * radial
                                 : (std::fabs(u.x) < 0.9 ? cross(u, Vec3{1, 0, 0}) : cross(u, Vec3{0, 1, 0}));
      const Vec3 unit_r = rho > 0 ? out_r : (1.0 / norm(out_r)) * out_r;
      const double dr = rho - s.radius;
      const double da = t < 0.5 * len ? -t : t - len;  // beyond the nearer end face
      const Vec3 unit_a = t < 0.5 * len ? -u : u;
      if (dr <= 0 && da <= 0) return dr > da ? DistanceSample{dr, unit_r} : DistanceSample{da, unit_a};
      if (da <= 0) return {dr, unit_r};
      if (dr <= 0) return {da, unit_a};
      const double dist = std::sqrt(dr * dr + da * da);
      return {dist, (dr / dist) * unit_r + (da / dist) * unit_a};
    }
  }
  return {};
}

// A body's φ at r_body: the least over its shapes [first, first + count). A
// bounded shape whose box is no nearer than the least so far is not sampled
// (it cannot be lower), so the answer is exactly the plain minimum's.
BLENDEM_HD inline double least_distance(const Shape* shapes, const SdfGridView* grids, unsigned first, unsigned count,
                                        Vec3 r_body) {
  double phi = INFINITY;
  for (unsigned s = first; s < first + count; ++s) {
    // φ of a shape is at least its box's distance (where φ ≤ 0: any distance above 0 will do).
    if (bounds_at_least(shapes[s], r_body, phi > 0 ? phi : 1e-150)) continue;
    const double d = sample_shape(shapes[s], grids, r_body).distance;
    phi = d < phi ? d : phi;
  }
  return phi;
}

}  // namespace blendem
