// The analytic rod (a solid cylinder with flat ends) against an independent
// answer: the exact distance to a finely faceted mesh of it (2048 sides:
// faceting below 0.02 µm), signed by whether the point is inside; its
// gradient against central differences of φ; and its box, which the wall
// kernel skips on, never closer than φ.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "blendem/geometry/mesh_shapes.hpp"
#include "blendem/geometry/triangle_bvh.hpp"
#include "blendem/walls/shape_builders.hpp"

namespace blendem {
namespace {

const Vec3 kA{0.01, 0.02, 0.03}, kB{0.04, 0.015, 0.05};
constexpr double kRadius = 0.003;

bool inside_rod(Vec3 p) {
  const Vec3 u = (1.0 / norm(kB - kA)) * (kB - kA);
  const double t = dot(p - kA, u);
  return t > 0 && t < norm(kB - kA) && norm(p - kA - t * u) < kRadius;
}

TEST(RodShape, DistanceIsTheExactSignedDistanceToTheSolid) {
  const Shape rod_shape = rod(kA, kB, kRadius);
  const TriangleBvh exact(cylinder_mesh(kA, kB, kRadius, 2048));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(0.002, 0.048), y(0.008, 0.028), z(0.022, 0.058);
  int inside = 0, near_edge = 0;
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p{x(rng), y(rng), z(rng)};
    const double d = std::sqrt(exact.distance2(p));
    const double expected = inside_rod(p) ? -d : d;
    const DistanceSample s = sample_shape(rod_shape, nullptr, p);
    worst = std::max(worst, std::fabs(s.distance - expected));
    inside += expected < 0;
    near_edge += std::fabs(expected) < 2e-3;
    EXPECT_NEAR(norm(s.gradient), 1.0, 1e-12);
  }
  EXPECT_LT(worst, 1e-7) << "largest |φ − exact| " << worst;
  EXPECT_GT(inside, 100);
  EXPECT_GT(near_edge, 1000);
}

TEST(RodShape, GradientIsTheSlopeOfTheDistance) {
  const Shape rod_shape = rod(kA, kB, kRadius);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> x(0.002, 0.048), y(0.008, 0.028), z(0.022, 0.058);
  const double h = 1e-7;
  int checked = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 p{x(rng), y(rng), z(rng)};
    const DistanceSample s = sample_shape(rod_shape, nullptr, p);
    const auto phi = [&](Vec3 q) { return sample_shape(rod_shape, nullptr, q).distance; };
    const Vec3 fd{(phi(p + Vec3{h, 0, 0}) - phi(p - Vec3{h, 0, 0})) / (2 * h),
                  (phi(p + Vec3{0, h, 0}) - phi(p - Vec3{0, h, 0})) / (2 * h),
                  (phi(p + Vec3{0, 0, h}) - phi(p - Vec3{0, 0, h})) / (2 * h)};
    // Where the nearest face changes within h (the medial surfaces inside)
    // φ has a kink and the differences a mixture: those points are left out.
    if (std::fabs(norm(fd) - 1) > 1e-4) continue;
    ++checked;
    EXPECT_NEAR(norm(fd - s.gradient), 0, 1e-5);
  }
  EXPECT_GT(checked, 4900);
}

TEST(RodShape, ItsBoxIsNeverNearerThanItsSurface) {
  const Shape rod_shape = rod(kA, kB, kRadius);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(-0.01, 0.06), y(-0.01, 0.05), z(0.0, 0.08);
  constexpr double kReach = 0.75e-3;
  int skipped = 0, touching_near_box = 0;
  for (int k = 0; k < 50000; ++k) {
    const Vec3 p{x(rng), y(rng), z(rng)};
    const double phi = sample_shape(rod_shape, nullptr, p).distance;
    if (beyond_bounds(rod_shape, p, kReach)) {
      ++skipped;
      EXPECT_GE(phi, kReach);
    } else {
      touching_near_box += phi < kReach;
    }
  }
  EXPECT_GT(skipped, 40000);
  EXPECT_GT(touching_near_box, 100);
  EXPECT_FALSE(beyond_bounds(cylinder_exterior({0, 0, 0}, {0, 0, 1}, 0.01), {1, 1, 1}, kReach));
}

// A body's φ skips the bounded shapes whose boxes are no nearer than the
// least so far: the answer is the plain minimum's, bit for bit, inside
// shapes too.
TEST(RodShape, ABodysLeastDistanceIsThePlainMinimum) {
  const std::vector<Shape> shapes = {cylinder_exterior({0, 0, 0}, {0, 0, 1}, 0.004), rod(kA, kB, kRadius),
                                     rod({0, 0, 0.01}, {0.03, 0, 0.01}, 0.003), capsule({0, 0, 0.03}, {0, 0.03, 0.03}, 0.003),
                                     rod({0, 0, 0.02}, {0, -0.03, 0.021}, 0.002)};
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> x(-0.04, 0.05), y(-0.04, 0.04), z(0.0, 0.06);
  int inside = 0;
  for (int k = 0; k < 50000; ++k) {
    const Vec3 p{x(rng), y(rng), z(rng)};
    double plain = INFINITY;
    for (const Shape& s : shapes) plain = std::min(plain, sample_shape(s, nullptr, p).distance);
    ASSERT_EQ(least_distance(shapes.data(), nullptr, 0, static_cast<unsigned>(shapes.size()), p), plain);
    inside += plain < 0;
  }
  EXPECT_GT(inside, 500);
}

}  // namespace
}  // namespace blendem
