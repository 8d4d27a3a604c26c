#pragma once
// Mixing-state pictures like the paper's Figs 5–9 (PNG, cairo): beads drawn
// black (type A) and white (type B) by the labels of one axis, in slices
// through the middle of the casing and seen from above.
#include <cstdint>
#include <string>
#include <vector>

#include "blendem/core/vec3.hpp"

namespace blendem {

struct BedPictureInput {
  std::vector<Vec3> position;        // m, by id
  std::vector<double> radius;        // m, by id
  std::vector<std::uint8_t> labels;  // by id: bit a set for type B along axis a
  // A mixture of groups: each bead coloured by its group (kGroupColours,
  // named in the caption) instead of by the labels; empty: by the labels.
  std::vector<std::uint16_t> group;  // by id
  std::vector<std::string> group_names;
  Vec3 lo, hi;                       // m, the casing's box
  double slab = 0;                   // m, thickness of the slices (0: two mean diameters)
  std::string caption;
};

// The colours of groups 0, 1, 2, ... (their names, for captions): black,
// white, then Okabe and Ito's colour-blind-safe orange, sky blue, green,
// yellow, blue, vermillion; then round again.
const char* group_colour_name(std::size_t group);

// Four panels side by side: the front slice (x–y through the middle of z) by the
// x labels and by the y labels, the side slice (z–y through the middle of x) and
// the top view, both by the z labels; for groups three panels: the front
// slice, the side slice and the top view, by group. Throws std::runtime_error naming the file.
void draw_bed_picture(const std::string& path, const BedPictureInput& input, int pixels_per_panel_height = 300);

}  // namespace blendem
