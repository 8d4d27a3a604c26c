#pragma once
// The particle–particle contacts of one slice of the neighbor list at once
// (verlet_list.hpp): one SIMD lane a row, the k-th entries of the slice's rows
// evaluated together, each lane summing its own row in list order. Each entry's
// arithmetic is pair_forces_of's (force_kernels.hpp), operation for operation,
// with the branches turned into selects: the results are bitwise those of the
// scalar kernel, on any vector width and any thread count.
#include <cstdint>

#include "blendem/integrate/force_kernels.hpp"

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
  bool particle_damping_mass = false;
  bool nominal_masses = true;
  double uniform_radius = 0;  // m, every particle's radius; 0 when they differ
  bool clamp_normal = true;
  double dt = 0;
};

// Per lane of the slice (its row: ListView::lane_row): the sums of the row's
// contacts, as pair_forces_of gives them, and its deepest contact as a
// fraction of the smaller diameter (0 and partner 0 when none).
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
// and zeroing it where the pair is apart.
void evaluate_pair_slice(const PairSliceIn& in, std::uint32_t slice, SliceSums& out);

}  // namespace blendem
