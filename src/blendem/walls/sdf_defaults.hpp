#pragma once
// Default grid parameters of a baked wall, from the beads that touch it.
namespace blendem {

// Half the smallest bead radius: trilinear error h²κ/8 stays near 0.1% of R
// for surfaces curved like the mixer's trough and ribbons.
inline double default_sdf_spacing(double min_radius) { return 0.5 * min_radius; }
// φ is exact from the surface to beyond the largest bead's reach, plus two cells.
inline double default_sdf_band(double max_radius, double spacing_radius) {
  return max_radius + 2 * default_sdf_spacing(spacing_radius);
}

}  // namespace blendem
