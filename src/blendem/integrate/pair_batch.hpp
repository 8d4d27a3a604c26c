#pragma once
// The particle–particle contacts of a run of neighbor-list entries at once, in
// one flat loop over entries that the compiler turns into SIMD lanes. Each
// entry's arithmetic is pair_forces_of's (force_kernels.hpp), operation for
// operation, with the branches turned into selects, and each particle then sums
// its own entries in list order: the results are bitwise those of the scalar
// kernel, on any vector width and any thread count.
#include <cstdint>

#include "blendem/integrate/force_kernels.hpp"

namespace blendem {

// Entries evaluated per batch: the batch's per-entry results (11 doubles an
// entry) stay in the core's L2 cache between the two loops.
inline constexpr std::uint32_t kPairBatch = 1024;
// Laws the batch takes (4 materials); a case with more uses the scalar kernel.
inline constexpr unsigned kPairBatchLaws = 16;

struct PairBatchIn {
  ParticleView particles;
  const std::uint32_t* __restrict neighbors;
  Vec3* __restrict tangential;
  const ContactLaw* __restrict laws;  // [type_i * type_count + type_j]
  unsigned type_count = 1;
  // The laws' numbers as plain arrays, which the SIMD lanes can gather.
  double stiffness[kPairBatchLaws], damping_factor[kPairBatchLaws], friction[kPairBatchLaws],
      nominal_damping[kPairBatchLaws];
  bool particle_damping_mass = false;
  bool nominal_masses = true;
  bool clamp_normal = true;
  double dt = 0;
};

// Per entry of the batch: the force and the torque on the row's particle (zero
// when not in contact), and the overlap as a fraction of the smaller diameter
// (−1: not in contact). Adding a pair apart's +0 changes a sum at most from −0
// to +0, which no later step tells apart.
struct PairBatchOut {
  double fx[kPairBatch], fy[kPairBatch], fz[kPairBatch];
  double tx[kPairBatch], ty[kPairBatch], tz[kPairBatch];
  double fraction[kPairBatch];
  double sx[kPairBatch], sy[kPairBatch], sz[kPairBatch];  // the entries' springs, in and out
};

// Copies the laws' numbers into `in`; false when there are more than the batch takes.
bool load_batch_laws(PairBatchIn& in);

// Whether this CPU runs a vector clone of the batch (AVX2 or wider); without
// one the scalar kernel is the faster, with the same results.
bool pair_batch_vectorised();

// Evaluates entries first .. first + count (count ≤ kPairBatch) of the list;
// owner[e] is the row (particle) of entry first + e. Advances each entry's
// tangential spring, and zeroes it where the pair is apart.
void evaluate_pair_batch(const PairBatchIn& in, std::uint32_t first, std::uint32_t count,
                         const std::uint32_t* __restrict owner, PairBatchOut& out);

}  // namespace blendem
