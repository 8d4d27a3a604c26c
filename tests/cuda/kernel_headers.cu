// Compile-only: the contact laws and the contact kernels build for a CUDA
// device (the GPU seam, issue 27). Each kernel below calls one of them from
// device code; nvcc refuses any function they reach that is host-only.
#include "blendem/contact/contact_law.hpp"
#include "blendem/integrate/contact_kernels.hpp"

namespace blendem {

struct NoLoad {
  Vec3 force;
  double torque = 0, power = 0;
};

// With the EPSD rolling spring beside the tangential one.
__global__ void law_kernel(const ContactLaw* law, const ContactGeometry* g, Vec3* spring, Vec3* rolling,
                           ContactForce* out) {
  const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
  out[i] = evaluate_contact(*law, g[i], 1e-5, spring[i], &rolling[i]);
}

__global__ void pair_kernel(ParticleView p, ListView list, const ContactLaw* laws, PairContact* out) {
  const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
  out[i] = pair_contact_of(i, i + 1, i, p, list, laws, 1, false, true, 1e-5);
}

__global__ void wall_kernel(ParticleView p, const Shape* shapes, const SdfGridView* grids, BodyPose pose,
                            const ContactLaw* law, WallTerms* out) {
  const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
  NoLoad load;
  wall_forces_of(i, p, shapes, grids, 0, 2, pose, true, *law, true, 1e-5, out[i], load);
}

}  // namespace blendem
