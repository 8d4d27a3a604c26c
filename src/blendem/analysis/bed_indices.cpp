#include "blendem/analysis/bed_indices.hpp"

#include <algorithm>

#include "blendem/core/constants.hpp"
#include "blendem/core/simd_clones.hpp"

namespace blendem {

namespace {
struct ContactCounts {
  std::uint32_t contacts = 0;
  std::uint32_t unlike[3] = {0, 0, 0};
};
}  // namespace

// Slice s's pairs in contact now (the pair kernel's test, 16 lanes at a time)
// and those of them whose labels differ, per labelling. Padding lists the row
// itself, and a lane with no row pads with the slice's first row: neither
// counts, as every listed partner is above its row.
BLENDEM_SIMD_CLONES
void count_slice_contacts(const NeighborList& list, const Vec3* position, const double* radius,
                          const std::uint32_t* label, std::size_t s, ContactCounts& out) {
  constexpr std::uint32_t L = kSliceRows;
  alignas(64) std::int32_t own[L];
  alignas(64) double x[L], y[L], z[L], r[L];
  alignas(64) std::uint32_t own_label[L];
  for (std::uint32_t l = 0; l < L; ++l) {
    const std::uint32_t row = list.lane_row[s * L + l];
    const std::uint32_t i = row != kNoRow ? row : list.lane_row[s * L];
    own[l] = static_cast<std::int32_t>(i);
    x[l] = position[i].x, y[l] = position[i].y, z[l] = position[i].z;
    r[l] = radius[i];
    own_label[l] = label[i];
  }
  const double* __restrict pos = &position[0].x;
  const std::uint32_t base = list.slice_start[s];
  const std::uint32_t width = (list.slice_start[s + 1] - base) / L;
  std::uint32_t contacts = 0, u0 = 0, u1 = 0, u2 = 0;
  for (std::uint32_t k = 0; k < width; ++k) {
    const std::uint32_t* __restrict partners = list.neighbors.data() + base + k * L;
#pragma omp simd reduction(+ : contacts, u0, u1, u2)
    for (std::uint32_t l = 0; l < L; ++l) {
      const std::int32_t j = static_cast<std::int32_t>(partners[l]), j3 = 3 * j;
      const double dx = x[l] - pos[j3], dy = y[l] - pos[j3 + 1], dz = z[l] - pos[j3 + 2];
      const double reach = r[l] + radius[j];
      const std::uint32_t touching = (dx * dx + dy * dy + dz * dz < reach * reach) & (j > own[l]);
      const std::uint32_t differ = own_label[l] ^ label[j];
      contacts += touching;
      u0 += touching & differ;
      u1 += touching & (differ >> 1);
      u2 += touching & (differ >> 2);
    }
  }
  out.contacts = contacts, out.unlike[0] = u0, out.unlike[1] = u1, out.unlike[2] = u2;
}

std::vector<MixingRow> mixing_rows(const Model& model, const State& state, const BedLabels& labels,
                                   const AnalysisSettings& settings) {
  const ParticleStore& p = state.particles;
  Vec3 lo, hi;
  container_box(model, lo, hi);
  const double d = model.materials.materials.at(0).diameter;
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
  // slice by slice in the order the slots are stored.
  const NeighborList& list = state.neighbors;
  std::uint64_t contacts = 0, unlike0 = 0, unlike1 = 0, unlike2 = 0;
  const std::ptrdiff_t slices = list.row_count() == n ? static_cast<std::ptrdiff_t>(list.slice_count()) : 0;
  std::vector<std::uint32_t> wide(slices > 0 ? n : 0);  // the labels as the lanes gather them
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(wide.size()); ++i) wide[i] = out[i];
#pragma omp parallel for schedule(static) reduction(+ : contacts, unlike0, unlike1, unlike2)
  for (std::ptrdiff_t s = 0; s < slices; ++s) {
    ContactCounts c;
    count_slice_contacts(list, p.position.data(), p.radius.data(), wide.data(), static_cast<std::size_t>(s), c);
    contacts += c.contacts, unlike0 += c.unlike[0], unlike1 += c.unlike[1], unlike2 += c.unlike[2];
  }
  const std::uint64_t unlike[3] = {unlike0, unlike1, unlike2};
  double y[3];  // the overall share of B per labelling, for the unlike-contact index
  std::uint64_t n_b0 = 0, n_b1 = 0, n_b2 = 0;
#pragma omp parallel for schedule(static) reduction(+ : n_b0, n_b1, n_b2)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i)
    n_b0 += bits[i] & 1, n_b1 += (bits[i] >> 1) & 1, n_b2 += (bits[i] >> 2) & 1;
  const std::uint64_t n_b[3] = {n_b0, n_b1, n_b2};
  for (int a = 0; a < 3; ++a) y[a] = n ? static_cast<double>(n_b[a]) / n : 0;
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
