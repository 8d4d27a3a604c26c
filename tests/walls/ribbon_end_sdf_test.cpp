// Where the paper's case 3-3 pinches its beads deepest: in the 1 mm slot
// between the end walls and the ribbons' ends and end rods (docs/GUARDS.md).
// A 1.5 mm bead there overlaps the two faces by 0.25 mm (16.7% of d) each:
// the geometry, not the walls' fields. The blade is made of its parts (a
// ribbons grid for each half, the shaft and the rods analytic), each its own
// contact, so that no field has the kink of a union where two parts meet (a
// rod and the shaft, a ribbon's end and its rod): baked as one grid, the
// trilinear field lay below the exact φ there by up to 0.11 mm, which a pinch
// in the corner felt as overlap. Here the blade as a case builds it, φ = the
// least over its shapes, against the exact distance to its mesh, at bead
// centres near every junction and in the slots.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "blendem/core/constants.hpp"
#include "blendem/geometry/ribbon_mixer.hpp"
#include "blendem/geometry/triangle_bvh.hpp"
#include "blendem/io/case_file.hpp"

namespace blendem {
namespace {

constexpr double kR = 0.75e-3;  // Table 1 bead radius

Case mixer_case() {
  CaseLoadOptions options;
  options.cache_dir = BLENDEM_TEST_CACHE;
  return load_case_text("[mixer]\ntype = \"ribbon_mixer\"\n[particles]\ncount = 10\n", "mixer.toml", options);
}

unsigned blade_of(const Model& model) {
  for (unsigned b = 0; b < model.bodies.size(); ++b)
    if (model.bodies[b].name == "blade") return b;
  ADD_FAILURE() << "no blade";
  return 0;
}

// The blade's φ at rest: the least over its shapes; `touching` counts the
// shapes a bead centred there overlaps (2 or more: a junction of parts).
double blade_phi(const Model& model, unsigned blade, Vec3 p, int& touching) {
  const Body& body = model.bodies[blade];
  double phi = 1e30;
  touching = 0;
  for (unsigned s = body.first_shape; s < body.first_shape + body.shape_count; ++s) {
    const double d = sample_shape(model.shapes[s], model.grids.data(), p).distance;
    phi = std::min(phi, d);
    touching += d < kR;
  }
  return phi;
}

// below: how far φ lies below the exact distance (what a pinch feels as
// overlap that is not there); above: beyond it (a softer contact).
struct Errors {
  int samples = 0, in_slot = 0, at_junction = 0;
  double below = 0, below_slot = 0, below_junction = 0, above = 0;
};

// Bead centres within a bead's reach of the blade, outside it, at z drawn by
// `z_of`, over every angle from the shaft to the outer ribbons.
template <class Z>
Errors compare(const Model& model, const TriangleBvh& exact, Vec3 axis, double L, Z z_of, int wanted) {
  const unsigned blade = blade_of(model);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(0, 2 * kPi), radius(0.005, 0.059);
  Errors e;
  for (int tries = 0; e.samples < wanted && tries < 4'000'000; ++tries) {
    const double a = angle(rng), r = radius(rng), z = z_of(rng);
    const Vec3 p = axis + Vec3{r * std::cos(a), r * std::sin(a), z};
    int touching = 0;
    const double phi = blade_phi(model, blade, p, touching);
    if (!(phi > 0.05e-3 && phi <= kR)) continue;
    const double d = std::sqrt(exact.distance2(p));
    if (d > kR) continue;
    ++e.samples;
    const double below = d - phi;
    e.below = std::max(e.below, below);
    e.above = std::max(e.above, -below);
    if (std::min(z, L - z) < kR) {  // a bead there overlaps the end wall: the pinch
      ++e.in_slot;
      e.below_slot = std::max(e.below_slot, below);
    }
    if (touching >= 2) {  // a rod and the shaft, a ribbon and its rod, two rods
      ++e.at_junction;
      e.below_junction = std::max(e.below_junction, std::fabs(below));
    }
  }
  return e;
}

// Below the exact φ the bounds hold the trilinear error of the ribbons'
// rounded edges (h²κ/8 = 0.012 mm at h = 0.375 mm, κ = 1/1.5 mm) and the
// meshes' facets (the shaft's and rods' 48 sides: 0.011 mm), far below the
// 0.1 mm of the one-grid blade. Above it the grid rounds the sharp edges of
// the ribbons' flat ends (where φ is convex, a trilinear interpolant lies
// above it): up to 0.4 cells, the edge bound of sdf_grid_test.cpp, which
// softens a contact there and never deepens one.
TEST(RibbonEndSdf, TheBladeIsExactInTheSlotsAtTheEndWalls) {
  const Case c = mixer_case();
  const RibbonMixer mixer = build_ribbon_mixer({});
  const TriangleBvh exact(mixer.blade);
  const double L = RibbonMixerSpec{}.casing_length;
  std::uniform_real_distribution<double> depth(0, 2.5e-3);
  int k = 0;
  const Errors e = compare(c.model, exact, mixer.axis_point, L,
                           [&](std::mt19937_64& rng) { return ++k % 2 ? depth(rng) : L - depth(rng); }, 20000);
  std::printf("%d samples (%d in the slot): φ below φ_exact by at most %.4f mm (in the slot %.4f mm), above by %.4f mm\n",
              e.samples, e.in_slot, e.below * 1e3, e.below_slot * 1e3, e.above * 1e3);
  ASSERT_EQ(e.samples, 20000);
  EXPECT_GT(e.in_slot, 1000);
  EXPECT_LT(e.below_slot, 0.025e-3);
  EXPECT_LT(e.below, 0.025e-3);
  EXPECT_LT(e.above, 0.15e-3);
}

TEST(RibbonEndSdf, TheBladeIsExactWhereItsPartsMeet) {
  const Case c = mixer_case();
  const RibbonMixer mixer = build_ribbon_mixer({});
  const TriangleBvh exact(mixer.blade);
  const double L = RibbonMixerSpec{}.casing_length;
  std::uniform_real_distribution<double> along(0, L);
  const Errors e = compare(c.model, exact, mixer.axis_point, L, [&](std::mt19937_64& rng) { return along(rng); },
                           20000);
  std::printf("%d samples (%d at junctions): φ below φ_exact by at most %.4f mm, above by %.4f mm; at junctions "
              "|φ − φ_exact| at most %.4f mm\n",
              e.samples, e.at_junction, e.below * 1e3, e.above * 1e3, e.below_junction * 1e3);
  ASSERT_EQ(e.samples, 20000);
  EXPECT_GT(e.at_junction, 200);
  EXPECT_LT(e.below_junction, 0.025e-3);
  EXPECT_LT(e.below, 0.025e-3);
  EXPECT_LT(e.above, 0.15e-3);
}

}  // namespace
}  // namespace blendem
