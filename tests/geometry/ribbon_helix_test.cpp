// The generated blade against the helices it is meant to follow (SPEC §4),
// with the formulas written here rather than taken from the builder: each
// ribbon's rounded radial edges lie on their arcs about helices of the
// requested diameter, width, pitch and phase, each ribbon turning the way
// that conveys as SPEC §4 says. A short run then shows the conveying: beads in
// front of each ribbon at its lowest point are pushed the right way along z.
// And the mixer's volumes against the trough formula and helix length ×
// cross-section.
#include <gtest/gtest.h>

#include <cmath>

#include "blendem/core/constants.hpp"
#include "blendem/fill/free_space.hpp"
#include "blendem/geometry/ribbon_mixer.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/particles/spawn.hpp"

namespace blendem {
namespace {

// One ribbon as SPEC §4 describes it: outer radius R, radial width w, on the
// lower (z < L/2) or upper half, outer or inner.
struct Helix {
  double R, w;
  double lead;    // m per rad of θ (the angle about the shaft from +x)
  double theta0;  // where the ribbon's centre line starts
  double z0;      // its z there
};

// SPEC §4: on the lower half the outer ribbon conveys towards the middle and
// the inner towards the end wall, the upper half mirrored. Turning right-handed
// about +z (the motion's positive speed), a ribbon whose centre line rises with
// θ (positive lead) pushes towards −z. Each half's ribbons span one pitch a
// turn, centred on its quarter of the length.
std::vector<Helix> spec_helices(const RibbonMixerSpec& s) {
  const double L = s.casing_length, p = s.pitch / (2 * kPi), span = s.pitch * s.turns;
  const double first = 0.25 * L - 0.5 * span;  // the lower ribbons' start
  return {
      {0.5 * s.outer_ribbon_diameter, s.outer_ribbon_width, -p, 0, first + span},             // lower outer: to +z
      {0.5 * s.inner_ribbon_diameter, s.inner_ribbon_width, +p, s.inner_phase, first},        // lower inner: to −z
      {0.5 * s.outer_ribbon_diameter, s.outer_ribbon_width, +p, 0, L - first - span},         // upper outer: to −z
      {0.5 * s.inner_ribbon_diameter, s.inner_ribbon_width, -p, s.inner_phase, L - first},    // upper inner: to +z
  };
}

// The axial offset of a point at angle θ and height z from the helix's
// centre line (the nearest winding), and where along the ribbon it is (rad).
void offset_from(const Helix& h, double theta, double z, double& zeta, double& along) {
  double s = theta - h.theta0;
  const double windings = std::round(((z - h.z0) / h.lead - s) / (2 * kPi));
  s += 2 * kPi * windings;
  along = s;
  zeta = z - (h.z0 + h.lead * s);
}

TEST(RibbonHelix, TheRibbonsEdgesLieOnTheirArcsAboutTheRequestedHelices) {
  for (const double pitch : {0.120, 0.100}) {
    RibbonMixerSpec spec;
    spec.pitch = pitch;
    const RibbonMixer mixer = build_ribbon_mixer(spec);
    const double t = spec.ribbon_thickness, L = spec.casing_length, turn = 2 * kPi * spec.turns;
    const std::vector<Helix> helices = spec_helices(spec);
    // The rounded edges: an arc of radius t/2 about a point t/2 inside each
    // radial edge. Nothing else of the blade has vertices at these radii (the
    // shaft is 5 mm, the rods' vertices lie at their ends: inside the shaft and
    // at each ribbon's middle radius).
    std::size_t counted[4][2] = {};
    for (const Vec3& v : mixer.blade.vertices) {
      const double x = v.x - mixer.axis_point.x, y = v.y - mixer.axis_point.y;
      const double r = std::hypot(x, y), theta = std::atan2(y, x);
      for (int k = 0; k < 4; ++k) {
        const Helix& h = helices[k];
        if ((k < 2) != (v.z < 0.5 * L)) continue;  // the half it belongs to
        for (int edge = 0; edge < 2; ++edge) {
          // edge 0: the outer edge, its arc centred at R − t/2, bulging out;
          // edge 1: the inner edge, centred at R − w + t/2, bulging in.
          const double centre = edge == 0 ? h.R - 0.5 * t : h.R - h.w + 0.5 * t;
          const double bulge = edge == 0 ? r - centre : centre - r;
          if (bulge <= 1e-9 || bulge > 0.5 * t + 1e-9) continue;
          double zeta, along;
          offset_from(h, theta, v.z, zeta, along);
          ASSERT_LT(std::fabs(zeta), 0.5 * t + 1e-9) << "ribbon " << k << " edge " << edge << " at z " << v.z;
          EXPECT_NEAR(bulge * bulge + zeta * zeta, 0.25 * t * t, 1e-12) << "ribbon " << k << " edge " << edge;
          EXPECT_GT(along, -1e-9) << "ribbon " << k;
          EXPECT_LT(along, turn + 1e-9) << "ribbon " << k;
          ++counted[k][edge];
        }
      }
    }
    // Each edge's arc has vertices all along the ribbon (180 segments a turn).
    for (int k = 0; k < 4; ++k)
      for (int edge = 0; edge < 2; ++edge) EXPECT_GT(counted[k][edge], 180u * 3) << "ribbon " << k << " edge " << edge;
  }
}

TEST(RibbonHelix, TheVolumesAreTheTroughsAndTheHelicesTimesTheirSections) {
  const RibbonMixerSpec s;
  const RibbonMixer m = build_ribbon_mixer(s);
  // U-trough: a half disc of radius a under the shaft, a rectangle above it.
  const double a = 0.5 * s.casing_width, L = s.casing_length;
  const double trough = (0.5 * kPi * a * a + 2 * a * (s.casing_height - a)) * L;
  EXPECT_NEAR(m.casing.volume() / trough, 1.0, 2e-4);  // 256 segments of the half circle
  // A ribbon: its stadium section ((w − t)·t + π t²/4) swept along a helix of
  // its centre's radius ρ; by Pappus for a helix, volume = section × ρ × angle
  // (the lead does not enter: the section is taken in the axial plane).
  double ribbons = 0;
  const double t = s.ribbon_thickness;
  // The rods: three a ribbon (at its ends and half way, one turn), each from
  // inside the shaft to the ribbon's middle radius: between their length
  // outside the shaft and their length from the axis.
  double rods_outside = 0, rods_from_axis = 0;
  const double rod_area = 0.25 * kPi * s.rod_diameter * s.rod_diameter;
  const std::pair<double, double> kinds[2] = {{0.5 * s.outer_ribbon_diameter, s.outer_ribbon_width},
                                              {0.5 * s.inner_ribbon_diameter, s.inner_ribbon_width}};
  for (const auto& [R, w] : kinds) {  // two ribbons of each kind
    ribbons += 2 * ((w - t) * t + 0.25 * kPi * t * t) * (R - 0.5 * w) * 2 * kPi * s.turns;
    rods_outside += 2 * 3 * rod_area * (R - 0.5 * w - 0.5 * s.shaft_diameter);
    rods_from_axis += 2 * 3 * rod_area * (R - 0.5 * w);
  }
  const double shaft = kPi * 0.25 * s.shaft_diameter * s.shaft_diameter * L;
  // The mesh holds its parts whole (their overlaps counted twice), its round
  // edges as facets a little inside the true arcs.
  const double blade = m.blade.volume();
  EXPECT_GT(blade, 0.99 * (ribbons + shaft + rods_outside));
  EXPECT_LT(blade, ribbons + shaft + rods_from_axis);
  std::printf("blade %.3f cm³: ribbons %.3f, shaft %.3f, rods %.2f-%.2f (formulas); trough %.1f cm³ against %.1f\n",
              blade * 1e6, ribbons * 1e6, shaft * 1e6, rods_outside * 1e6, rods_from_axis * 1e6,
              m.casing.volume() * 1e6, trough * 1e6);
}

// Beads at rest without gravity on the line where each ribbon passes lowest
// (x = 0, under the shaft at the ribbon's middle radius), along its half; the
// blade turns half a turn at 120 rpm and sweeps through them all.
TEST(RibbonHelix, EachRibbonPushesTheBeadsInFrontOfItTheWaySpecSaysAlongZ) {
  CaseLoadOptions options;
  options.cache_dir = BLENDEM_TEST_CACHE;
  const Case c = load_case_text(
      "[simulation]\ntime_step = \"1e-5 s\"\ngravity = [0, 0, 0]\n[mixer]\ntype = \"ribbon_mixer\"\n"
      "speed = \"120 rpm\"\n[particles]\ncount = 1\n",
      "handedness.toml", options);
  const RibbonMixerSpec spec;
  const std::vector<Helix> helices = spec_helices(spec);
  const double y0 = spec.shaft_height(), L = spec.casing_length;
  State state;
  std::vector<int> group;
  for (int k = 0; k < 4; ++k) {
    const double rho = helices[k].R - 0.5 * helices[k].w;
    const double z_mid = k < 2 ? 0.25 * L : 0.75 * L;
    for (double z = z_mid - 0.045; z <= z_mid + 0.045; z += 2e-3)
      for (const double x : {-1e-3, 1e-3}) {
        const Vec3 r{x, y0 - rho, z};
        if (!is_free(c.model, r, 0.75e-3 + 0.2e-3)) continue;  // where a ribbon or rod is now
        add_particle(state.particles, c.model.materials, 0, r);
        group.push_back(k);
      }
  }
  std::vector<double> z_start(state.particles.size());
  for (std::size_t i = 0; i < z_start.size(); ++i) z_start[state.particles.id[i]] = state.particles.position[i].z;
  advance(c.model, state, 25000);  // 0.25 s: half a turn
  double shift[4] = {}, count[4] = {};
  for (std::size_t i = 0; i < state.particles.size(); ++i) {
    const std::uint32_t id = state.particles.id[i];
    shift[group[id]] += state.particles.position[i].z - z_start[id];
    ++count[group[id]];
  }
  const double sign[4] = {+1, -1, -1, +1};  // lower outer, lower inner, upper outer, upper inner
  const char* name[4] = {"lower outer", "lower inner", "upper outer", "upper inner"};
  for (int k = 0; k < 4; ++k) {
    const double mean = shift[k] / count[k];
    std::printf("%s ribbon: the beads in front of it moved %+.2f mm along z on average\n", name[k], mean * 1e3);
    EXPECT_GT(sign[k] * mean, 5e-3) << name[k];
  }
}

}  // namespace
}  // namespace blendem
