#pragma once
// Mixing indices of a two-type bed (SPEC §6): the Lacey index (Eq. 6–13) on
// cubic sampling cells, the indices that come from the same cell statistics
// (Kramer, Ashton–Valentin, relative standard deviation), and one that needs
// no cells: the share of unlike contacts. Types are given per array index
// (true: type B).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "blendem/core/vec3.hpp"

namespace blendem {

// s = ratio^(1/3)·d: the paper's sample-to-particle volume ratio 247 with d³
// as the particle volume gives s = 9.41 mm for d = 1.5 mm.
double cell_side_from_ratio(double ratio, double diameter);

struct CellSampling {
  Vec3 lo, hi;                 // m, the box cut into cells (the casing's bounds), from lo
  double side = 0;             // m
  double diameter = 0;         // m, of the beads
  double keep_fraction = 0.7;  // a cell is kept with at least this share of the close-packed count
  double packing = 0.74;       // the close-packed solids fraction behind that count
};

struct CellIndices {
  std::size_t cells_total = 0, cells_kept = 0;
  double n_rand = 0;        // mean bead count of the kept cells
  double y = 0;             // overall share of type B
  double sigma2 = 0;        // Eq. 9 over the kept cells
  double sigma0_2 = 0;      // Eq. 6, fully segregated
  double sigmar_2 = 0;      // Eq. 7, fully random
  double sigma2_std_error = 0;  // σ²·√(2/(n − 1))
  double lacey = 0;         // Eq. 8: (σ0² − σ²)/(σ0² − σr²); 0 segregated, 1 random
  double lacey_std_error = 0;   // from the standard error of σ²
  double kramer = 0;        // (σ0 − σ)/(σ0 − σr)
  double ashton_valentin = 0;  // (ln σ0² − ln σ²)/(ln σ0² − ln σr²); NaN when σ² = 0
  double rsd = 0;           // σ / y, relative standard deviation of the cell shares
};

// The cells of the box along x, y and z (the last ones may stick out of it);
// throws std::invalid_argument for a side or diameter that is not positive.
struct CellGridDims {
  long nx = 0, ny = 0, nz = 0;
};
CellGridDims dims_of(const CellSampling& s);

// Beads outside the box are not counted in any cell (nor in y). The indices
// are NaN when fewer than two cells are kept or one type is missing.
CellIndices cell_indices(const std::vector<Vec3>& positions, const std::vector<bool>& is_b, const CellSampling& s);

// Bead counts per cell for up to three labellings at once (bit a of
// labels[i] set: type B in labelling a), from one pass over the beads (run
// in parallel; integer counts, so the result does not depend on threads).
struct CellCounts {
  std::size_t cells_total = 0, n_all = 0;
  std::size_t n_b[3] = {0, 0, 0};
  std::vector<std::uint32_t> count, count_b[3];
};
CellCounts count_cells(const std::vector<Vec3>& positions, const std::vector<std::uint8_t>& labels, int labellings,
                       const CellSampling& s);
// The indices of labelling a from those counts.
CellIndices indices_from_counts(const CellCounts& counts, int a, const CellSampling& s);

// The indices from the kept cells' statistics: r.y (the overall share) and
// r.cells_kept set, `sum_sq` = Σ (y_i − y)² and `beads` their beads in all.
// Leaves them NaN below two cells.
void finish_indices(CellIndices& r, double sum_sq, double beads);

// The share of unlike pairs among the contacts, divided by its value for
// random labels, 2·y·(1 − y): near 0 for separated halves (only the interface
// touches), 1 for a random mix. `pairs` lists contacts as array-index pairs.
double unlike_contact_index(const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                            const std::vector<bool>& is_b);
// The same from counts: `unlike` of `contacts` pairs unlike, y the overall share of B.
double unlike_contact_index(std::uint64_t unlike, std::uint64_t contacts, double y);

}  // namespace blendem
