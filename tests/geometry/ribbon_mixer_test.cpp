// The generated mixer: closed meshes with outward normals whose volumes agree
// with the volumes of their parts.
#include "blendem/geometry/ribbon_mixer.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "blendem/geometry/mesh_shapes.hpp"

namespace blendem {
namespace {

void expect_closed_and_outward(const TriangleMesh& m) {
  const MeshReport r = inspect_mesh(m, 1e-14);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.inconsistent_edges, 0u);
  EXPECT_EQ(r.degenerate_faces, 0u);
  EXPECT_FALSE(r.inside_out);
}

TEST(RibbonMixer, CasingAndBladeAreClosedWithTheirPartsVolumes) {
  for (bool box : {false, true}) {
    RibbonMixerSpec spec;
    spec.box_casing = box;
    const RibbonMixer m = build_ribbon_mixer(spec);
    expect_closed_and_outward(m.casing);
    expect_closed_and_outward(m.blade);
    EXPECT_NEAR(m.casing.volume() / m.casing_volume, 1.0, 0.02);
    EXPECT_NEAR(m.blade.volume() / m.blade_parts_volume, 1.0, 0.02);
    std::printf("casing %.1f cm³ (parts %.1f), blade %.2f cm³ (parts %.2f), %zu + %zu triangles\n",
                m.casing.volume() * 1e6, m.casing_volume * 1e6, m.blade.volume() * 1e6, m.blade_parts_volume * 1e6,
                m.casing.faces.size(), m.blade.faces.size());
  }
}

TEST(RibbonMixer, DefaultsMatchTheSpec) {
  const RibbonMixer m = build_ribbon_mixer({});
  const Vec3 lo = m.casing.bounds_min(), hi = m.casing.bounds_max();
  EXPECT_NEAR(lo.x, -0.065, 1e-9);
  EXPECT_NEAR(hi.x, 0.065, 1e-9);
  EXPECT_NEAR(lo.y, 0.0, 1e-6);  // the trough's lowest polygon vertex is on the floor
  EXPECT_NEAR(hi.y, 0.135, 1e-9);
  EXPECT_NEAR(hi.z, 0.250, 1e-9);
  const Vec3 blo = m.blade.bounds_min(), bhi = m.blade.bounds_max();
  EXPECT_NEAR(bhi.x, 0.057, 1e-4);  // outer ribbon radius
  EXPECT_NEAR(blo.y, 0.065 - 0.057, 1e-4);
  EXPECT_GT(blo.z, 0.0 - 1e-12);
  EXPECT_LT(bhi.z, 0.250 + 1e-12);
}

TEST(RibbonMixer, RefusesPartsThatDoNotFit) {
  RibbonMixerSpec spec;
  spec.outer_ribbon_diameter = 0.140;
  EXPECT_THROW(build_ribbon_mixer(spec), std::invalid_argument);
  spec = {};
  spec.inner_ribbon_diameter = 0.110;
  EXPECT_THROW(build_ribbon_mixer(spec), std::invalid_argument);
  spec = {};
  spec.pitch = 0.2;
  EXPECT_THROW(build_ribbon_mixer(spec), std::invalid_argument);
}

// The clearances from the spec's formulas against the built meshes: the
// blade's vertices off the shaft, measured from the shaft axis and the walls
// (to 0.05 mm: the facets of the rounded edges fall short of the true arcs).
TEST(RibbonMixer, ClearancesAreTheGapsOfTheBuiltBlade) {
  for (const double pitch : {0.100, 0.086}) {
    RibbonMixerSpec spec;
    spec.pitch = pitch;
    spec.outer_ribbon_diameter = pitch < 0.1 ? 0.094 : 0.114;
    const RibbonMixer mixer = build_ribbon_mixer(spec);
    const double L = spec.casing_length, a = 0.5 * spec.casing_width;
    double max_r = 0, min_z = L, lower_top = 0, upper_bottom = L;
    for (const Vec3& v : mixer.blade.vertices) {
      const double r = std::hypot(v.x - mixer.axis_point.x, v.y - mixer.axis_point.y);
      if (r < 0.5 * spec.shaft_diameter + 1e-4) continue;  // the shaft runs wall to wall
      max_r = std::max(max_r, r);
      min_z = std::min({min_z, v.z, L - v.z});
      if (v.z < 0.5 * L)
        lower_top = std::max(lower_top, v.z);
      else
        upper_bottom = std::min(upper_bottom, v.z);
    }
    const std::vector<Clearance> gaps = ribbon_mixer_clearances(spec);
    ASSERT_EQ(gaps.size(), 5u);
    EXPECT_NEAR(gaps[0].gap, a - max_r, 5e-5) << gaps[0].what;
    EXPECT_NEAR(gaps[1].gap, min_z, 5e-5) << gaps[1].what;
    EXPECT_NEAR(gaps[2].gap, upper_bottom - lower_top, 1e-4) << gaps[2].what;
    EXPECT_NEAR(gaps[3].gap,
                0.5 * spec.outer_ribbon_diameter - spec.outer_ribbon_width - 0.5 * spec.inner_ribbon_diameter, 1e-12);
  }
  // The paper's mixer: 8 mm to the trough, 1 mm to the end walls.
  const std::vector<Clearance> paper = ribbon_mixer_clearances(RibbonMixerSpec{});
  EXPECT_NEAR(paper[0].gap, 0.008, 1e-12);
  EXPECT_NEAR(paper[1].gap, 0.001, 1e-12);
}

TEST(MeshShapes, SolidsHaveTheirExactVolumes) {
  EXPECT_NEAR(box_mesh({0, 0, 0}, {1, 2, 3}).volume(), 6.0, 1e-12);
  const double sphere = 4.0 / 3.0 * 3.14159265358979 * 8;
  EXPECT_NEAR(sphere_mesh({1, 1, 1}, 2, 5).volume() / sphere, 1.0, 0.002);
  const double cyl = 3.14159265358979 * 0.25 * 4;
  EXPECT_NEAR(cylinder_mesh({0, 0, 0}, {0, 4, 0}, 0.5, 512).volume() / cyl, 1.0, 1e-4);
  expect_closed_and_outward(sphere_mesh({0, 0, 0}, 1, 3));
  expect_closed_and_outward(cylinder_mesh({0, 0, 0}, {1, 1, 1}, 0.3, 32));
}

}  // namespace
}  // namespace blendem
