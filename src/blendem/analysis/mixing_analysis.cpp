#include "blendem/analysis/mixing_analysis.hpp"

#include "blendem/analysis/component_mixing.hpp"

#include <algorithm>

#include "blendem/core/constants.hpp"
#include "blendem/core/prefetch.hpp"

namespace blendem {

std::vector<MixingRow> mixing_rows(const Model& model, const State& state, const BedLabels& labels,
                                   const AnalysisSettings& settings) {
  const ParticleStore& p = state.particles;
  Vec3 lo, hi;
  container_box(model, lo, hi);
  const double d = settings.bead_diameter > 0 ? settings.bead_diameter : model.materials.materials.at(0).diameter;
  const std::size_t n = p.size();
  // Each bead's three labels (bit a: above the median plane along a), by
  // array index. Plain pointers: a byte store may alias anything, and through
  // the vectors each iteration would reload them (10-16% of mixing_rows).
  std::vector<std::uint8_t> bits(n);
  const std::uint32_t* __restrict id = p.id.data();
  const std::uint8_t* __restrict by_id = labels.bits.data();
  std::uint8_t* __restrict out = bits.data();
  const std::size_t ids = labels.bits.size();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) out[i] = id[i] < ids ? by_id[id[i]] : 0;
  // Unlike contacts of the three labellings in one pass over the neighbor
  // list, each pair once (integer counts: the same on any thread count),
  // slice by slice in the order the slots are stored (padding lists the row
  // itself, and a lane with no row is all padding).
  // The partners' positions of the slice two ahead are fetched first: the
  // pass waits on them, not on its arithmetic. With one radius for all, the
  // partners' radii are not read (the same sum).
  const NeighborList& list = state.neighbors;
  std::uint64_t contacts = 0, unlike0 = 0, unlike1 = 0, unlike2 = 0;
  const std::ptrdiff_t slices = list.row_count() == n ? static_cast<std::ptrdiff_t>(list.slice_count()) : 0;
  const double uniform = state.work.uniform_radius;
  constexpr std::ptrdiff_t kAhead = 2;
#pragma omp parallel for schedule(static) reduction(+ : contacts, unlike0, unlike1, unlike2)
  for (std::ptrdiff_t s = 0; s < slices; ++s) {
    if (s + kAhead < slices)
      for (std::uint32_t e = list.slice_start[s + kAhead]; e < list.slice_start[s + kAhead + 1]; ++e)
        prefetch(&p.position[list.neighbors[e]]);
    for (std::uint32_t e = list.slice_start[s]; e < list.slice_start[s + 1]; ++e) {
      const std::size_t i = list.lane_row[s * kSliceRows + e % kSliceRows], j = list.neighbors[e];
      if (i == kNoRow || j <= i) continue;
      const double reach = uniform > 0 ? uniform + uniform : p.radius[i] + p.radius[j];
      if (norm2(p.position[i] - p.position[j]) >= reach * reach) continue;
      ++contacts;
      const unsigned differ = bits[i] ^ bits[j];
      unlike0 += differ & 1;
      unlike1 += (differ >> 1) & 1;
      unlike2 += (differ >> 2) & 1;
    }
  }
  const std::uint64_t unlike[3] = {unlike0, unlike1, unlike2};
  double y[3];  // the overall share of B per labelling, for the unlike-contact index
  std::uint64_t n_b0 = 0, n_b1 = 0, n_b2 = 0;
#pragma omp parallel for schedule(static) reduction(+ : n_b0, n_b1, n_b2)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i)
    n_b0 += bits[i] & 1, n_b1 += (bits[i] >> 1) & 1, n_b2 += (bits[i] >> 2) & 1;
  const std::uint64_t n_b[3] = {n_b0, n_b1, n_b2};
  for (int a = 0; a < 3; ++a) y[a] = n ? static_cast<double>(n_b[a]) / n : 0;
  // Each component's vertical segregation, along −gravity (y without gravity).
  std::vector<double> segregation;
  if (!settings.components.empty()) {
    const double g = norm(model.gravity);
    const Vec3 up = g > 0 ? (-1.0 / g) * model.gravity : Vec3{0, 1, 0};
    std::vector<double> height(n);
    for (std::size_t i = 0; i < n; ++i) height[i] = dot(p.position[i], up);
    segregation = vertical_segregations(height, p.type, settings.components.size());
  }
  std::vector<MixingRow> rows_out;
  for (double ratio : settings.ratios) {
    const double side = cell_side_from_ratio(ratio, settings.reference_diameter > 0 ? settings.reference_diameter : d);
    const CellSampling sampling{lo, hi, side, d, settings.keep_fraction, settings.packing};
    const CellCounts counts = count_cells(p.position, bits, 3, sampling);
    MixingRow mean{3, ratio, sampling.side, {}, 0};
    for (int a = 0; a < 3; ++a) {
      MixingRow r{a, ratio, sampling.side, indices_from_counts(counts, a, sampling),
                  unlike_contact_index(unlike[a], contacts, y[a])};
      mean.cells.lacey += r.cells.lacey / 3;
      mean.cells.lacey_std_error += r.cells.lacey_std_error / 3;
      mean.unlike_contacts += r.unlike_contacts / 3;
      rows_out.push_back(r);
    }
    rows_out.push_back(mean);
    if (!settings.components.empty()) {
      const ComponentCells cells =
          count_component_cells(p.position, p.radius, p.type, settings.components.size(), sampling);
      for (std::size_t k = 0; k < settings.components.size(); ++k)
        rows_out.push_back({-1, ratio, sampling.side, component_indices(cells, k, sampling), NAN,
                            static_cast<int>(k), segregation[k]});
    }
  }
  return rows_out;
}

SurfaceField surface_field_of(const Model& model, const State& state, const SurfaceSettings& settings) {
  Vec3 lo, hi;
  container_box(model, lo, hi);
  const double d = model.materials.materials.at(0).diameter;
  const ParticleStore& p = state.particles;
  return surface_field(p.position, p.radius, p.velocity, lo, hi, settings.cells_x, settings.cells_z,
                       settings.depth > 0 ? settings.depth : 3 * d);
}

double rotations_at(const Model& model, double time) {
  for (const Body& b : model.bodies)
    if (b.motion.enabled) return b.motion.angle_at(time) / (2 * kPi);
  return 0;
}

}  // namespace blendem
