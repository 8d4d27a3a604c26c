// Baked SDFs of finely meshed solids against their exact distances, at the
// default spacing (half the bead radius), in the contact band. Within two
// cells of an edge the exact field has a kink (inside a box) or curls with
// radius φ (outside), which no trilinear grid follows: there the value error
// is held to a bound of its own and the normal is not compared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "blendem/core/constants.hpp"
#include "blendem/geometry/mesh_shapes.hpp"
#include "blendem/geometry/sdf_bake.hpp"
#include "blendem/walls/sdf_defaults.hpp"

namespace blendem {
namespace {

constexpr double kR = 0.75e-3;  // Table 1 bead radius

struct Exact {
  double distance;  // free side positive
  Vec3 normal;      // unit
  bool smooth;      // false near edges, where φ has a kink or a tight curl within a cell or two
};

struct Errors {
  double max_value = 0, max_angle_deg = 0, max_edge_value = 0;
  int samples = 0, normal_samples = 0;
};

// Random points with exact φ in (0, R]: the particle centres of every contact.
Errors compare(const SdfGrid& grid, Vec3 lo, Vec3 hi, const std::function<Exact(Vec3)>& exact) {
  const SdfGridView view = grid.view();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(lo.x, hi.x), uy(lo.y, hi.y), uz(lo.z, hi.z);
  Errors e;
  for (int tries = 0; e.samples < 20000 && tries < 50'000'000; ++tries) {
    const Vec3 r{ux(rng), uy(rng), uz(rng)};
    const Exact x = exact(r);
    if (!(x.distance > 0 && x.distance <= kR)) continue;
    const DistanceSample s = sample_grid(view, r);
    ++e.samples;
    const double error = std::fabs(s.distance - x.distance);
    if (!x.smooth) {
      e.max_edge_value = std::max(e.max_edge_value, error);
      continue;
    }
    e.max_value = std::max(e.max_value, error);
    const double c = std::clamp(dot(s.gradient, x.normal) / norm(s.gradient), -1.0, 1.0);
    e.max_angle_deg = std::max(e.max_angle_deg, std::acos(c) * 180 / kPi);
    ++e.normal_samples;
  }
  return e;
}

void expect_within_limits(const Errors& e) {
  EXPECT_EQ(e.samples, 20000);
  EXPECT_GT(e.normal_samples, 5000);
  EXPECT_LT(e.max_value, 0.01 * kR) << "value error " << e.max_value / kR * 100 << "% of R";
  EXPECT_LT(e.max_angle_deg, 1.0);
  EXPECT_LT(e.max_edge_value, 0.2 * kR);  // 0.4 cells
  std::printf("value error %.3f%% of R, normal error %.3f deg (%d samples); near edges %.2f%% of R (%d samples)\n",
              e.max_value / kR * 100, e.max_angle_deg, e.normal_samples, e.max_edge_value / kR * 100,
              e.samples - e.normal_samples);
}

TEST(SdfGrid, SphereMatchesExactDistanceInTheContactBand) {
  const Vec3 c{0.01, 0.02, -0.005};
  const double a = 0.02;
  const SdfBakeSettings s{default_sdf_spacing(kR), default_sdf_band(kR, kR), FreeSide::outside};
  const SdfGrid grid = bake_sdf(sphere_mesh(c, a, 6), s);
  const Vec3 pad{a + kR, a + kR, a + kR};
  expect_within_limits(compare(grid, c - pad, c + pad, [&](Vec3 r) {
    const Vec3 d = r - c;
    return Exact{norm(d) - a, (1.0 / norm(d)) * d, true};
  }));
}

TEST(SdfGrid, CylinderMatchesExactDistanceInTheContactBand) {
  const double a = 0.015, half = 0.02;
  const SdfBakeSettings s{default_sdf_spacing(kR), default_sdf_band(kR, kR), FreeSide::outside};
  const SdfGrid grid = bake_sdf(cylinder_mesh({0, 0, -half}, {0, 0, half}, a, 2048), s);
  const double h = s.spacing;
  const Vec3 pad{a + kR, a + kR, half + kR};
  expect_within_limits(compare(grid, -1.0 * pad, pad, [&](Vec3 r) {
    const double rho = std::hypot(r.x, r.y);
    const double dr = rho - a, dz = std::fabs(r.z) - half;
    const Vec3 radial{r.x / rho, r.y / rho, 0};
    if (dr > 0 && dz > 0) {  // beside the rim: distance to a circle
      const double d = std::hypot(dr, dz);
      return Exact{d, (dr / d) * radial + Vec3{0, 0, std::copysign(dz / d, r.z)}, false};
    }
    const bool smooth = std::max(dr, dz) < 0 || std::min(dr, dz) < -2 * h;
    if (dr > dz) return Exact{dr, radial, smooth};
    return Exact{dz, {0, 0, std::copysign(1.0, r.z)}, smooth};
  }));
}

// The exact φ of a box for particles outside it (sign = +1) or inside (−1).
Exact box_distance(Vec3 r, Vec3 lo, Vec3 hi, double sign, double h) {
  const Vec3 c = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const double q[3] = {std::fabs(r.x - c.x) - half.x, std::fabs(r.y - c.y) - half.y, std::fabs(r.z - c.z) - half.z};
  const double side[3] = {std::copysign(1.0, r.x - c.x), std::copysign(1.0, r.y - c.y), std::copysign(1.0, r.z - c.z)};
  const Vec3 g{std::max(q[0], 0.0) * side[0], std::max(q[1], 0.0) * side[1], std::max(q[2], 0.0) * side[2]};
  const double outside = norm(g);
  if (outside > 0) {
    int near_faces = 0;
    for (double v : q) near_faces += v > -2 * h;
    return {sign * outside, (sign / outside) * g, near_faces == 1};
  }
  // Inside: the nearest face; smooth unless a second face is nearly as near.
  int best = 0;
  for (int a = 1; a < 3; ++a)
    if (q[a] > q[best]) best = a;
  double second = -1e300;
  for (int a = 0; a < 3; ++a)
    if (a != best) second = std::max(second, q[a]);
  Vec3 n;
  (best == 0 ? n.x : best == 1 ? n.y : n.z) = sign * side[best];
  return {sign * q[best], n, q[best] - second > kR + 2 * h};
}

TEST(SdfGrid, BoxMatchesExactDistanceOutsideAndInside) {
  const Vec3 lo{-0.02, 0.001, -0.01}, hi{0.02, 0.031, 0.01};
  const double h = default_sdf_spacing(kR);
  const Vec3 pad{kR, kR, kR};
  for (FreeSide side : {FreeSide::outside, FreeSide::inside}) {
    const double sign = side == FreeSide::outside ? 1 : -1;
    const SdfGrid grid = bake_sdf(box_mesh(lo, hi), {h, default_sdf_band(kR, kR), side});
    const Errors e = compare(grid, lo - pad, hi + pad, [&](Vec3 r) { return box_distance(r, lo, hi, sign, h); });
    expect_within_limits(e);
  }
}

}  // namespace
}  // namespace blendem
