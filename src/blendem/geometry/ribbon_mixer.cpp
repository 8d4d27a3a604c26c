#include "blendem/geometry/ribbon_mixer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "blendem/core/constants.hpp"
#include "blendem/geometry/mesh_shapes.hpp"

namespace blendem {
namespace {

constexpr int kArcPoints = 10;        // per rounded edge of a ribbon section
constexpr int kRoundSegments = 48;    // shaft and rods
constexpr int kTroughSegments = 256;  // half-cylinder bottom

struct Ribbon {
  double outer_radius, width;
  double lead;    // m per rad, signed: which way the ribbon conveys
  double theta0;  // rad
  double z0;      // m, z of the section centre at theta0
};

}  // namespace

const std::vector<MixerParameter>& ribbon_mixer_parameters() {
  using S = RibbonMixerSpec;
  static const std::vector<MixerParameter> list = {
      {"casing_width", dim::length, &S::casing_width, "interior width across the shaft (x); the trough radius is half"},
      {"casing_height", dim::length, &S::casing_height, "interior height (y), floor at y = 0"},
      {"casing_length", dim::length, &S::casing_length, "interior length along the shaft (z)"},
      {"shaft_diameter", dim::length, &S::shaft_diameter, "shaft diameter"},
      {"outer_ribbon_diameter", dim::length, &S::outer_ribbon_diameter, "outer diameter of the outer ribbons"},
      {"outer_ribbon_width", dim::length, &S::outer_ribbon_width, "radial width of the outer ribbons"},
      {"inner_ribbon_diameter", dim::length, &S::inner_ribbon_diameter, "outer diameter of the inner ribbons"},
      {"inner_ribbon_width", dim::length, &S::inner_ribbon_width, "radial width of the inner ribbons"},
      {"ribbon_thickness", dim::length, &S::ribbon_thickness, "axial thickness of every ribbon (rounded edges)"},
      {"pitch", dim::length, &S::pitch, "axial advance of a ribbon per turn"},
      {"turns", dim::none, &S::turns, "turns of each ribbon on each half of the shaft"},
      {"inner_phase", dim::angle, &S::inner_phase, "angle of the inner ribbons' start from the outer ones'"},
      {"rod_diameter", dim::length, &S::rod_diameter, "diameter of the rods joining ribbons and shaft"},
      {"segments_per_turn", dim::none, &S::segments_per_turn, "mesh segments per ribbon turn"},
  };
  return list;
}

void check_ribbon_mixer(const RibbonMixerSpec& s) {
  auto need = [](bool ok, const char* key, const char* what) {
    if (!ok) throw std::invalid_argument(std::string(key) + ": " + what);
  };
  for (const MixerParameter& p : ribbon_mixer_parameters())
    need(s.*p.value > 0 && std::isfinite(s.*p.value), p.key, "must be a positive number");
  need(s.casing_height > 0.5 * s.casing_width || s.box_casing, "casing_height",
       "must exceed half the casing width (the trough radius)");
  need(s.outer_ribbon_diameter < s.casing_width, "outer_ribbon_diameter", "must be below the casing width");
  need(s.shaft_height() + 0.5 * s.outer_ribbon_diameter < s.casing_height, "outer_ribbon_diameter",
       "the ribbons would reach the lid");
  need(s.inner_ribbon_diameter < s.outer_ribbon_diameter - 2 * s.outer_ribbon_width, "inner_ribbon_diameter",
       "the inner ribbons must lie inside the outer ones");
  need(s.inner_ribbon_diameter - 2 * s.inner_ribbon_width > s.shaft_diameter, "inner_ribbon_width",
       "the inner ribbons would reach the shaft");
  need(s.outer_ribbon_width >= s.ribbon_thickness && s.inner_ribbon_width >= s.ribbon_thickness, "ribbon_thickness",
       "must not exceed the ribbons' widths");
  need(s.pitch * s.turns + s.ribbon_thickness < 0.5 * s.casing_length, "pitch",
       "pitch × turns must leave room for a ribbon on each half of the shaft");
  need(s.rod_diameter < s.pitch * 0.5, "rod_diameter", "must be well below the pitch");
  need(s.segments_per_turn >= 16, "segments_per_turn", "must be at least 16");
}

std::vector<Clearance> ribbon_mixer_clearances(const RibbonMixerSpec& s) {
  const double outer_r = 0.5 * s.outer_ribbon_diameter, inner_r = 0.5 * s.inner_ribbon_diameter;
  const double span = s.pitch * s.turns, lower_start = 0.25 * s.casing_length - 0.5 * span;
  const double t = s.ribbon_thickness;
  // A box casing is nearest to the ribbons at its floor and side walls, both
  // half the width from the shaft, as the trough is everywhere.
  return {
      {"outer ribbons to the casing", s.shaft_height() - outer_r},
      {"ribbon ends to the end walls", lower_start - 0.5 * t},
      // The end rods stand at the ribbons' middle ends, thicker than the ribbons.
      {"outer ribbons of the two halves, at the middle",
       s.casing_length - 2 * (lower_start + span) - 2 * std::max(0.5 * t, 0.5 * s.rod_diameter)},
      {"inner ribbons to the outer ones", outer_r - s.outer_ribbon_width - inner_r},
      {"inner ribbons to the shaft", inner_r - s.inner_ribbon_width - 0.5 * s.shaft_diameter},
  };
}

RibbonMixer build_ribbon_mixer(const RibbonMixerSpec& s) {
  check_ribbon_mixer(s);
  RibbonMixer m;
  const double a = 0.5 * s.casing_width, y0 = s.shaft_height(), L = s.casing_length;
  m.axis_point = {0, y0, 0};

  if (s.box_casing) {
    m.casing = box_mesh({-a, 0, 0}, {a, s.casing_height, L});
    m.casing_volume = 2 * a * s.casing_height * L;
  } else {
    std::vector<Point2> profile;
    for (int k = 0; k <= kTroughSegments; ++k) {
      const double t = kPi + kPi * k / kTroughSegments;  // left, bottom, right
      profile.push_back({a * std::cos(t), y0 + a * std::sin(t)});
    }
    profile.push_back({a, s.casing_height});
    profile.push_back({-a, s.casing_height});
    m.casing = extrude_convex(profile, 0, L);
    m.casing_volume = (0.5 * kPi * a * a + 2 * a * (s.casing_height - y0)) * L;
  }

  // Blade, built about the z axis and moved onto the shaft axis at the end.
  const double shaft_r = 0.5 * s.shaft_diameter, rod_r = 0.5 * s.rod_diameter, t = s.ribbon_thickness;
  append_mesh(m.blade, cylinder_mesh({0, 0, 0}, {0, 0, L}, shaft_r, kRoundSegments));
  m.blade_parts_volume += kPi * shaft_r * shaft_r * L;
  const double turn = 2 * kPi * s.turns, lead = s.pitch / (2 * kPi);
  const double span = s.pitch * s.turns;             // axial extent of a ribbon's centre line
  const double lower_start = 0.25 * L - 0.5 * span;  // the lower half's ribbons are centred on L/4
  const int steps = static_cast<int>(std::ceil(s.segments_per_turn * s.turns));
  // A positive turn about +z moves a ribbon with positive lead towards −z, so
  // on the lower half the outer ribbon (to the middle) has negative lead and
  // the inner (to the end wall) positive; the upper half mirrors both.
  const std::vector<Ribbon> ribbons = {
      {0.5 * s.outer_ribbon_diameter, s.outer_ribbon_width, -lead, 0, lower_start + span},
      {0.5 * s.inner_ribbon_diameter, s.inner_ribbon_width, lead, s.inner_phase, lower_start},
      {0.5 * s.outer_ribbon_diameter, s.outer_ribbon_width, lead, 0, L - lower_start - span},
      {0.5 * s.inner_ribbon_diameter, s.inner_ribbon_width, -lead, s.inner_phase, L - lower_start},
  };
  m.shaft_radius = shaft_r;
  m.ribbon_halves.resize(2);
  for (std::size_t k = 0; k < ribbons.size(); ++k) {
    const Ribbon& r = ribbons[k];
    const double centre = r.outer_radius - 0.5 * r.width;
    const TriangleMesh ribbon = helical_sweep(stadium(centre, r.width, t, kArcPoints), r.theta0, turn, r.z0, r.lead, steps);
    append_mesh(m.blade, ribbon);
    append_mesh(m.ribbon_halves[k / 2], ribbon);
    m.blade_parts_volume += turn * ((r.width - t) * t + 0.25 * kPi * t * t) * centre;
    // Rods at both ends and every half turn, from inside the shaft to the ribbon's middle.
    std::vector<double> rod_angles;
    for (double d = 0; d < turn - 1e-6; d += kPi) rod_angles.push_back(d);
    rod_angles.push_back(turn);
    // The end rods stand off the end walls by at least the ribbons' own gap
    // (and 0.5 mm): moved along the ribbon where they would come closer.
    const double gap = std::max(5e-4, lower_start - 0.5 * t);
    const double z_lo = rod_r + gap, z_hi = L - rod_r - gap;
    for (double dtheta : rod_angles) {
      const double z_end = r.z0 + r.lead * dtheta;
      if (z_end < z_lo) dtheta = (z_lo - r.z0) / r.lead;
      if (z_end > z_hi) dtheta = (z_hi - r.z0) / r.lead;
      const double th = r.theta0 + dtheta, z = r.z0 + r.lead * dtheta;
      const Vec3 dir{std::cos(th), std::sin(th), 0};
      const double start = 0.5 * shaft_r;
      const BladeRod rod{Vec3{0, 0, z} + start * dir, Vec3{0, 0, z} + centre * dir, rod_r};
      append_mesh(m.blade, cylinder_mesh(rod.a, rod.b, rod_r, kRoundSegments));
      m.rods.push_back(rod);
      m.blade_parts_volume += kPi * rod_r * rod_r * (centre - start);
    }
  }
  translate_mesh(m.blade, m.axis_point);
  for (TriangleMesh& half : m.ribbon_halves) translate_mesh(half, m.axis_point);
  for (BladeRod& rod : m.rods) {
    rod.a += m.axis_point;
    rod.b += m.axis_point;
  }
  return m;
}

}  // namespace blendem

namespace blendem {

void set_ribbon_mixer_parameter(RibbonMixerSpec& spec, const std::string& key, const std::string& value) {
  if (key == "casing") {
    if (value != "trough" && value != "box") throw std::invalid_argument("casing: must be \"trough\" or \"box\"");
    spec.box_casing = value == "box";
    return;
  }
  for (const MixerParameter& p : ribbon_mixer_parameters()) {
    if (key != p.key) continue;
    std::string error;
    const std::optional<Quantity> q = parse_quantity(value, error);
    if (!q) throw std::invalid_argument(key + ": " + error);
    if (!dimension_accepts(p.dimension, q->dimension))
      throw std::invalid_argument(key + ": expected a quantity of dimension " + to_string(p.dimension) + ", got \"" +
                                  value + "\"");
    spec.*p.value = q->value_si;
    return;
  }
  std::string known = "casing";
  for (const MixerParameter& p : ribbon_mixer_parameters()) known += std::string(", ") + p.key;
  throw std::invalid_argument("unknown ribbon mixer parameter '" + key + "' (known: " + known + ")");
}

}  // namespace blendem
