// The surface field on built beds: a layered bed whose top layer moves one way
// and whose buried beads move another, so that the field shows only the top.
#include "blendem/analysis/surface_velocity.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

namespace blendem {
namespace {

constexpr double kD = 1.5e-3, kR = 0.75e-3;

struct Bed {
  std::vector<Vec3> position, velocity;
  std::vector<double> radius;
  void add(Vec3 r, Vec3 v) {
    position.push_back(r);
    velocity.push_back(v);
    radius.push_back(kR);
  }
};

// A 27 × 52 top view over 130 × 250 mm, beads on a lattice of one diameter;
// the surface height steps from segment to segment along x, so each finds its own top.
Bed layered_bed(double depth_layers) {
  Bed bed;
  for (double x = -65e-3 + kR; x < 65e-3; x += kD)
    for (double z = kR; z < 250e-3; z += kD) {
      const int layers = 20 + static_cast<int>((x + 65e-3) / (130e-3 / 27)) % 5;
      for (int j = 0; j < layers; ++j) {
        const bool top = j >= layers - depth_layers;
        // Top layer: a known field; below it: fast the other way.
        const Vec3 v = top ? Vec3{0.1 + x, 0.3, 0.2 - 0.5 * z} : Vec3{-5, 0, 5};
        bed.add({x, kR + j * kD, z}, v);
      }
    }
  return bed;
}

TEST(SurfaceField, TopLayerOnlyWithItsMeanVelocity) {
  // Centres within 3 d below the highest top: the top three layers (the fourth
  // lies exactly 3.5 d below the top, outside).
  const Bed bed = layered_bed(3);
  const SurfaceField f = surface_field(bed.position, bed.radius, bed.velocity, {-65e-3, 0, 0}, {65e-3, 0.135, 0.25},
                                       27, 52, 3 * kD);
  ASSERT_EQ(f.count.size(), 27u * 52u);
  EXPECT_NEAR(f.dx, 130e-3 / 27, 1e-15);
  EXPECT_NEAR(f.dz, 250e-3 / 52, 1e-15);
  for (int iz = 0; iz < 52; ++iz)
    for (int ix = 0; ix < 27; ++ix) {
      const std::size_t k = iz * 27 + ix;
      ASSERT_GT(f.count[k], 0u);
      EXPECT_EQ(f.count[k] % 3, 0u) << "whole columns of three beads";
      // The mean of a linear field over the segment's beads: the field at their mean position.
      double mx = 0, mz = 0;
      int n = 0;
      for (std::size_t i = 0; i < bed.position.size(); ++i) {
        const Vec3 r = bed.position[i];
        if (static_cast<int>((r.x + 65e-3) / f.dx) == ix && static_cast<int>(r.z / f.dz) == iz &&
            bed.velocity[i].x > -1) {
          mx += r.x, mz += r.z, ++n;
        }
      }
      ASSERT_EQ(static_cast<unsigned>(n), f.count[k]);
      EXPECT_NEAR(f.vx[k], 0.1 + mx / n, 1e-12);
      EXPECT_NEAR(f.vz[k], 0.2 - 0.5 * mz / n, 1e-12);
    }
}

TEST(SurfaceField, DepthIsAParameter) {
  // A depth of L diameters takes the top L beads of each column (the next
  // centre lies (L + ½)·d below the top), and nothing from below them.
  for (int layers = 1; layers <= 3; ++layers) {
    const Bed bed = layered_bed(layers);
    const SurfaceField f = surface_field(bed.position, bed.radius, bed.velocity, {-65e-3, 0, 0},
                                         {65e-3, 0.135, 0.25}, 27, 52, layers * kD);
    std::vector<unsigned> columns(27 * 52, 0);  // bead columns a segment, laid out as layered_bed lays them
    for (double x = -65e-3 + kR; x < 65e-3; x += kD)
      for (double z = kR; z < 250e-3; z += kD)
        ++columns[static_cast<int>(z / f.dz) * 27 + static_cast<int>((x + 65e-3) / f.dx)];
    for (std::size_t k = 0; k < f.count.size(); ++k) {
      EXPECT_EQ(f.count[k], columns[k] * static_cast<unsigned>(layers)) << layers << " layers, segment " << k;
      EXPECT_GT(f.vx[k], -1) << "a buried bead was counted";
    }
  }
}

TEST(SurfaceField, TheSameBitsOnAnyThreadCountAsSummedInBeadOrder) {
  // A shuffled, jittered bed with random velocities: however the field is
  // computed, on however many threads, its sums come in bead order.
  Bed bed = layered_bed(3);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = bed.position.size(); i > 1; --i) {
    const std::size_t j = rng() % i;
    std::swap(bed.position[i - 1], bed.position[j]);
  }
  for (std::size_t i = 0; i < bed.position.size(); ++i) {
    bed.position[i] += Vec3{0.3 * kR * u(rng), 0.3 * kR * u(rng), 0.3 * kR * u(rng)};
    bed.velocity[i] = {u(rng), u(rng), u(rng)};
  }
  const Vec3 lo{-65e-3, 0, 0}, hi{65e-3, 0.135, 0.25};
  // One pass in bead order, as the field is defined.
  const SurfaceField f1 = surface_field(bed.position, bed.radius, bed.velocity, lo, hi, 27, 52, 3 * kD);
  std::vector<double> top(27 * 52, -INFINITY), vx(27 * 52, 0), vz(27 * 52, 0);
  std::vector<unsigned> count(27 * 52, 0);
  auto cell = [&](Vec3 r) {
    const double x = (r.x - lo.x) / f1.dx, z = (r.z - lo.z) / f1.dz;
    return x >= 0 && x < 27 && z >= 0 && z < 52 ? static_cast<int>(z) * 27 + static_cast<int>(x) : -1;
  };
  for (std::size_t i = 0; i < bed.position.size(); ++i)
    if (const int k = cell(bed.position[i]); k >= 0) top[k] = std::max(top[k], bed.position[i].y + bed.radius[i]);
  for (std::size_t i = 0; i < bed.position.size(); ++i)
    if (const int k = cell(bed.position[i]); k >= 0 && !(bed.position[i].y < top[k] - 3 * kD))
      ++count[k], vx[k] += bed.velocity[i].x, vz[k] += bed.velocity[i].z;
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    const SurfaceField f = surface_field(bed.position, bed.radius, bed.velocity, lo, hi, 27, 52, 3 * kD);
    for (std::size_t k = 0; k < count.size(); ++k) {
      ASSERT_EQ(f.count[k], count[k]) << threads << " threads, segment " << k;
      const double mx = count[k] ? vx[k] / count[k] : 0, mz = count[k] ? vz[k] / count[k] : 0;
      ASSERT_EQ(std::memcmp(&f.vx[k], &mx, sizeof mx), 0) << threads << " threads, segment " << k;
      ASSERT_EQ(std::memcmp(&f.vz[k], &mz, sizeof mz), 0) << threads << " threads, segment " << k;
    }
  }
  omp_set_num_threads(saved);
}

TEST(SurfaceProfiles, RotationAverageOfSegmentSpeeds) {
  // Two samples of a 3 × 4 field; the average is of |v| per segment,
  // not |mean v| (a turning flow would cancel).
  SurfaceField a;
  a.nx = 3, a.nz = 4, a.dx = 1, a.dz = 2;
  a.count.assign(12, 1);
  a.vx.assign(12, 0);
  a.vz.assign(12, 0);
  for (int k = 0; k < 12; ++k) a.vx[k] = k;       // speed k
  SurfaceField b = a;
  for (int k = 0; k < 12; ++k) b.vx[k] = -3.0 * k; // speed 3k
  b.count[11] = 0;                                  // not filled in this sample
  const SurfaceProfiles p = average_profiles({a, b});
  ASSERT_EQ(p.along_x.size(), 3u);
  ASSERT_EQ(p.along_z.size(), 4u);
  for (int k = 0; k < 11; ++k) EXPECT_DOUBLE_EQ(p.mean_speed[k], 2.0 * k);
  EXPECT_DOUBLE_EQ(p.mean_speed[11], 11.0);
  // Along x through the middle of z (rows 1 and 2): mean of k = 3 + ix and 6 + ix.
  for (int ix = 0; ix < 3; ++ix) EXPECT_DOUBLE_EQ(p.along_x[ix], 0.5 * (2.0 * (3 + ix) + 2.0 * (6 + ix)));
  // Along z through the middle of x (column 1).
  for (int iz = 0; iz < 4; ++iz) EXPECT_DOUBLE_EQ(p.along_z[iz], iz == 3 ? 2.0 * 10 : 2.0 * (3 * iz + 1));
  EXPECT_DOUBLE_EQ(p.central, 0.5 * (2.0 * 4 + 2.0 * 7));
  EXPECT_DOUBLE_EQ(p.highest, 20.0);
  // A segment filled in fewer than half the samples (a stray bead) is left
  // out of the highest speed, though it keeps its mean in the field.
  SurfaceField e = a;
  e.vx.assign(12, 1.0);
  e.vx[5] = 100;
  SurfaceField f = e;
  f.count[5] = 0;
  const SurfaceProfiles q = average_profiles({e, f, f});
  EXPECT_DOUBLE_EQ(q.highest, 1.0);
  EXPECT_DOUBLE_EQ(q.mean_speed[5], 100.0);
  EXPECT_DOUBLE_EQ(p.x[0], 0.5);
  EXPECT_DOUBLE_EQ(p.z[3], 7.0);
}

}  // namespace
}  // namespace blendem
