// Where the paper's case 3-3 pinches its beads deepest: in the 1 mm slot
// between the end walls and the ribbons' ends and end rods (docs/GUARDS.md).
// A 1.5 mm bead there overlaps the two faces by 0.25 mm (16.7% of d) each:
// the geometry, not the grid, whose φ on the parts' faces is the mesh's exact
// distance (at case 3-3's logged contacts: to 1 µm in the median). Where the parts of the blade meet (a ribbon's end and
// its rod, a rod and the shaft) the union's φ has a kink that no trilinear
// grid follows, and there the error is held to bounds: 0.1 mm in the slot
// (the rods' corner with the shaft at the wall), 0.15 mm beside it (0.4
// cells, the edge bound of sdf_grid_test.cpp). Where the grid lies below the
// exact φ, that much is added to a pinch: an artefact of baking the blade as
// one grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "blendem/core/constants.hpp"
#include "blendem/geometry/ribbon_mixer.hpp"
#include "blendem/geometry/sdf_bake.hpp"
#include "blendem/geometry/triangle_bvh.hpp"
#include "blendem/walls/sdf_defaults.hpp"

namespace blendem {
namespace {

constexpr double kR = 0.75e-3;  // Table 1 bead radius

TEST(RibbonEndSdf, TheBakedBladeIsExactInTheSlotAtTheEndWalls) {
  const RibbonMixerSpec spec;
  const RibbonMixer mixer = build_ribbon_mixer(spec);
  const SdfBakeSettings settings{default_sdf_spacing(kR), default_sdf_band(kR, kR), FreeSide::outside};
  const SdfGrid grid = bake_sdf(mixer.blade, settings);
  const SdfGridView view = grid.view();
  const TriangleBvh exact(mixer.blade);
  // Bead centres that fit the slot against the end wall (0 < z < R beside a
  // face at 1 mm) or touch the blade near it, over every angle, from the
  // shaft to the outer ribbons, at both end walls.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(0, 2 * kPi), radius(0.005, 0.059), depth(0, 2.5e-3);
  const double L = spec.casing_length;
  double worst = 0, worst_slot = 0;
  int samples = 0, in_slot = 0;
  for (int tries = 0; samples < 20000 && tries < 2'000'000; ++tries) {
    const double a = angle(rng), r = radius(rng), z0 = depth(rng);
    const double z = tries % 2 ? z0 : L - z0;
    const Vec3 p = mixer.axis_point + Vec3{r * std::cos(a), r * std::sin(a), z};
    const DistanceSample s = sample_grid(view, p);
    // Outside the blade and within a bead's reach of it (the sign is the grid's:
    // a centre inside the ribbon is not a contact the pinch makes).
    if (!(s.distance > 0.05e-3 && s.distance <= kR)) continue;
    const double d = std::sqrt(exact.distance2(p));
    if (d > kR) continue;
    ++samples;
    const double error = std::fabs(s.distance - d);
    worst = std::max(worst, error);
    if (z0 < kR) {  // a bead there overlaps the end wall: the pinch
      ++in_slot;
      worst_slot = std::max(worst_slot, error);
    }
  }
  std::printf("%d samples (%d in the slot): largest |φ_grid − φ_exact| %.4f mm (in the slot %.4f mm), %.2f%% of d\n",
              samples, in_slot, worst * 1e3, worst_slot * 1e3, worst / (2 * kR) * 100);
  ASSERT_EQ(samples, 20000);
  EXPECT_GT(in_slot, 1000);
  EXPECT_LT(worst_slot, 0.1e-3);
  EXPECT_LT(worst, 0.15e-3);
}

}  // namespace
}  // namespace blendem
