#pragma once
// The mixing indices of a running bed, per classification axis (the labels of
// t = 0) and per sampling-cell ratio, plus their mean over the three axes.
#include <cmath>
#include <string>
#include <vector>

#include "blendem/analysis/mixing_index.hpp"
#include "blendem/analysis/surface_velocity.hpp"
#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"
#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

struct AnalysisSettings {
  double interval = 0.1;             // s of simulated time between rows of mixing.csv; 0: off
  std::vector<double> ratios{247};   // sample-cell to particle volume ratios (SPEC §6)
  double keep_fraction = 0.7;
  double packing = 0.74;
  // The diameter the ratios refer to: the original beads' under coarse
  // graining, so that a cell is the same volume at any scale factor; 0: the beads'.
  double reference_diameter = 0;
  // The beads' (volume-mean) diameter the close-packed count of a cell
  // follows; 0: the first material's.
  double bead_diameter = 0;
  // The mixture's components, by type (the [[particles]] groups' names):
  // each gets rows of its own (component_mixing.hpp); empty: none.
  std::vector<std::string> components;
  SurfaceSettings surface;
};

struct MixingRow {
  int axis = 0;  // 0, 1, 2 for x, y, z; 3 for the mean of the three (Lacey only); −1: a component's
  double ratio = 0, side = 0;
  CellIndices cells;
  double unlike_contacts = 0;
  int component = -1;        // the type whose beads are labelled (axis −1)
  double segregation = NAN;  // the component's vertical segregation index
};

std::vector<MixingRow> mixing_rows(const Model& model, const State& state, const BedLabels& labels,
                                   const AnalysisSettings& settings);

// The surface field of the bed over the container's top view (SPEC §7).
SurfaceField surface_field_of(const Model& model, const State& state, const SurfaceSettings& settings);

// Blade rotations at time t: the angle of the first turning body over 2π (0 without one).
double rotations_at(const Model& model, double time);

}  // namespace blendem
