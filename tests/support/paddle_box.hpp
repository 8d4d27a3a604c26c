#pragma once
// The determinism test's box with a turning paddle, closer packed and with
// gravity onto its 20 × 40 mm floor: 5000 beads that touch within a few ms,
// stirred, with live pair springs and wall slots. Shared by the split tests
// in one process and across MPI ranks.
#include "blendem/fill/lattice.hpp"
#include "blendem/integrate/step.hpp"
#include "support/scenario.hpp"

namespace blendem::test {

struct PaddleBox {
  Model model;
  State state;
};

// The box `steps` steps after the lattice (2500: 0.025 s, some thousand live springs).
inline PaddleBox paddle_box(unsigned steps) {
  PaddleBox box;
  Material mat = table1_material();
  const Vec3 lo{0, 0, 0}, hi{0.02, 0.04, 0.02};
  box.model = model_with(mat, lo, hi);
  box.model.gravity = {0, 0, -9.81};  // onto the 20 × 40 mm floor
  add_box(box.model, lo, hi, 0.9, 0.3);
  const unsigned paddle =
      add_body(box.model, "paddle", {capsule({0.01, 0.004, 0.002}, {0.01, 0.004, 0.018}, 0.002)}, lo, hi);
  box.model.bodies[paddle].motion = {true, {0.01, 0.01, 0.01}, {0, 0, 1}, 20.0, 0.01, 0};
  box.model.build_contact_laws();
  // Closer than the determinism test's, so that the beads touch within a few ms.
  LatticeSpec lattice{{0.001, 0.008, 0.001}, {0.019, 0.039, 0.019}, 1.55e-3, 0.01e-3, 5000, 9};
  add_particles(box.state.particles, box.model.materials, 0, lattice_positions(lattice));
  initialize(box.model, box.state);
  advance(box.model, box.state, steps);
  return box;
}

// One box for every test of a suite, stepped once.
inline const PaddleBox& stirred_box() {
  static const PaddleBox box = paddle_box(2500);
  return box;
}

}  // namespace blendem::test
