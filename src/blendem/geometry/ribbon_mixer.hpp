#pragma once
// The reference ribbon mixer (SPEC §4) as two closed meshes: the casing (the
// cavity the powder lives in) and the blade assembly (shaft, four helical
// ribbons, rods), both with outward normals, in m. Every dimension is a
// parameter; the defaults are the paper's mixer.
#include <string>
#include <vector>

#include "blendem/core/units.hpp"
#include "blendem/geometry/triangle_mesh.hpp"

namespace blendem {

struct RibbonMixerSpec {
  bool box_casing = false;         // a plain box instead of the U-trough
  double casing_width = 0.130;     // m, x
  double casing_height = 0.135;    // m, y (floor at 0)
  double casing_length = 0.250;    // m, z
  double shaft_diameter = 0.010;   // m; the shaft axis is at x = 0, y = casing_width/2
  double outer_ribbon_diameter = 0.114, outer_ribbon_width = 0.007;  // m
  double inner_ribbon_diameter = 0.074, inner_ribbon_width = 0.011;  // m
  double ribbon_thickness = 0.003;  // m, axial, with rounded edges
  double pitch = 0.120;             // m per turn
  double turns = 1;                 // per half of the shaft
  double inner_phase = 1.5707963267948966;  // rad, where the inner ribbons start relative to the outer ones
  double rod_diameter = 0.006;      // m
  double segments_per_turn = 180;   // mesh resolution of the ribbons

  double shaft_height() const { return 0.5 * casing_width; }
};

// One settable parameter: its key (as in --set key=value and in a case file's
// [mixer] table), its dimension and where it lives.
struct MixerParameter {
  const char* key;
  Dimension dimension;
  double RibbonMixerSpec::*value;
  const char* help;
};
const std::vector<MixerParameter>& ribbon_mixer_parameters();

// Checks that the parts fit together (ribbons inside the casing, inner inside
// outer, ...); throws std::invalid_argument naming the parameter.
void check_ribbon_mixer(const RibbonMixerSpec& spec);

// A rod of the blade: a solid cylinder with flat ends, a to b (m).
struct BladeRod {
  Vec3 a, b;
  double radius = 0;
};

struct RibbonMixer {
  TriangleMesh casing, blade;  // blade: the whole assembly (pictures, STL, bounds)
  // The blade's parts as its walls are made of them, each its own contact so
  // that no field has a kink where two parts meet: the ribbons of each half
  // of the shaft (lower z, then upper: a grid each), the rods (analytic), the
  // shaft (an analytic cylinder of shaft_radius about the axis).
  std::vector<TriangleMesh> ribbon_halves;
  std::vector<BladeRod> rods;
  double shaft_radius = 0;
  double casing_volume = 0;  // m³, from the casing's own formula
  double blade_parts_volume = 0;  // m³, the sum of the parts' volumes (overlaps counted twice, as in the mesh)
  Vec3 axis_point;  // the shaft axis passes here along +z
};

RibbonMixer build_ribbon_mixer(const RibbonMixerSpec& spec);

// The narrowest gaps a bead can be caught in as the blade turns: what a coarse
// bead l times larger than the original ones must still pass through
// (docs/COARSE_GRAIN.md).
struct Clearance {
  const char* what;
  double gap = 0;  // m
};
std::vector<Clearance> ribbon_mixer_clearances(const RibbonMixerSpec& spec);

}  // namespace blendem

namespace blendem {
// Sets one parameter from text such as "114 mm" (a bare number is SI), or
// casing = "trough" | "box". Throws std::invalid_argument naming the key.
void set_ribbon_mixer_parameter(RibbonMixerSpec& spec, const std::string& key, const std::string& value);
}  // namespace blendem
