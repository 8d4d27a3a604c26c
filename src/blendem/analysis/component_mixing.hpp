#pragma once
// Mixing of a real mixture's components (the [[particles]] groups): the
// Lacey index of each component against the rest with p its volume share
// (not ½), from volume shares per cell, and a vertical segregation index.
// docs/ANALYSIS.md has the formulas.
#include <cstdint>
#include <vector>

#include "blendem/analysis/mixing_index.hpp"

namespace blendem {

// Each cell's bead count and bead volumes, whole and per component, in
// integer quanta of (r/r_max)³·2³² so that sums do not depend on the threads.
struct ComponentCells {
  std::size_t cells_total = 0, components = 0;
  std::vector<std::uint32_t> count;            // [cell]
  std::vector<std::uint64_t> volume;           // [cell]
  std::vector<std::uint64_t> component_volume;  // [component·cells + cell]
  std::uint64_t volume_all = 0;                 // of the beads in the box
  std::vector<std::uint64_t> volume_of;         // [component], in the box
  double quantum = 0;                           // quanta per m³ of r³
};
ComponentCells count_component_cells(const std::vector<Vec3>& positions, const std::vector<double>& radius,
                                     const std::vector<std::uint16_t>& type, std::size_t components,
                                     const CellSampling& s);

// The Lacey index (and its siblings) of component `c` against the rest: a
// cell's share is its volume share of c, p (CellIndices::y) the box's;
// σ_r² = p(1 − p)/n̄ with n̄ the kept cells' mean bead count. A cell counts
// when its beads' volume is at least keep_fraction × packing of its own (for
// beads of one size, the count rule of cell_indices): by count, cells of
// coarse beads alone would be dropped and the index inflated. unlike_contacts
// is not defined here.
CellIndices component_indices(const ComponentCells& cells, std::size_t c, const CellSampling& s);

// Vertical segregation of component c: its beads' mean height against all
// the beads', over the same for the most segregated arrangement of the same
// heights (c's beads all on top, or all at the bottom): +1 all of c on top,
// −1 all at the bottom, near 0 mixed. `height` per bead (along −gravity).
// NaN when c has no beads or every bead.
double vertical_segregation(const std::vector<double>& height, const std::vector<std::uint16_t>& type,
                            std::size_t c);
// The same for components 0 … components − 1, the heights sorted once.
std::vector<double> vertical_segregations(const std::vector<double>& height, const std::vector<std::uint16_t>& type,
                                          std::size_t components);

}  // namespace blendem
