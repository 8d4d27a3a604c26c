#pragma once
// The particle–particle contacts of one slice of the neighbor list at once
// (verlet_list.hpp): one SIMD lane a row, the k-th entries of the slice's rows
// evaluated together, each lane summing its own row in list order, and the
// column's reactions then added to the partners lane by lane (the list holds
// each pair once, from the lower index). Each entry's arithmetic is
// pair_contact_of's (contact_kernels.hpp), operation for operation, with the
// branches turned into selects: the results are bitwise those of the scalar
// slice, on any vector width and any thread count.
#include <cstdint>

#include "blendem/integrate/contact_kernels.hpp"

namespace blendem {

// Laws the slice kernel takes (4 materials); a case with more uses the scalar kernel.
inline constexpr unsigned kSliceLaws = 16;

struct PairSliceIn {
  ParticleView particles;
  ListView list;
  const ContactLaw* __restrict laws;  // [type_i * type_count + type_j]
  unsigned type_count = 1;
  // The laws' numbers as plain arrays, which the SIMD lanes can gather.
  double stiffness[kSliceLaws], damping_factor[kSliceLaws], friction[kSliceLaws], nominal_damping[kSliceLaws];
  double effective_modulus[kSliceLaws], effective_shear_modulus[kSliceLaws], rolling_friction[kSliceLaws],
      rolling_damping[kSliceLaws], cohesion_energy_density[kSliceLaws];
  bool hertz_mindlin = false;  // the laws are Hertz–Mindlin (every pair's: MaterialTable)
  RollingModel rolling = RollingModel::none;  // every pair's (EPSD: the list's history holds the rolling spring)
  bool cohesion = false;       // with the simplified JKR cohesion (every pair's)
  bool particle_damping_mass = false;
  bool nominal_masses = true;
  double uniform_radius = 0;  // m, every particle's radius; 0 when they differ
  bool clamp_normal = true;
  double dt = 0;
};

// Per lane of the slice (its row: ListView::lane_row): the sums of the row's
// own entries' contacts, and its deepest contact as a fraction of the smaller
// diameter (0 and partner 0 when none).
struct SliceSums {
  double fx[kSliceRows], fy[kSliceRows], fz[kSliceRows];
  double tx[kSliceRows], ty[kSliceRows], tz[kSliceRows];
  double deepest[kSliceRows];
  std::uint32_t contacts[kSliceRows], partner[kSliceRows];
};

// Copies the laws' numbers into `in`; false when there are more than the kernel takes.
bool load_slice_laws(PairSliceIn& in);

// Whether this CPU runs a vector clone of the slice kernel (AVX2 or wider);
// without one the scalar kernel is the faster, with the same results.
bool pair_slice_vectorised();

// Evaluates the rows of slice `slice`, advancing each entry's tangential spring
// and zeroing it where the pair is apart. The rows' own sums go to `out`; the
// partners' reactions are added into particles.force and .torque at once, so
// no other thread may be adding to those partners meanwhile (pair_phase.cpp's plan).
void evaluate_pair_slice(const PairSliceIn& in, std::uint32_t slice, SliceSums& out);
// The same, entry by entry through pair_contact_of, in the same order: the
// kernel for a CPU without a vector clone or a case with more laws.
void evaluate_pair_slice_scalar(const PairSliceIn& in, std::uint32_t slice, SliceSums& out);

}  // namespace blendem
