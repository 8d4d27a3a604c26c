#pragma once
// Small models and states built in code for the tests.
#include <cstring>
#include <vector>

#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/particles/spawn.hpp"
#include "blendem/walls/shape_builders.hpp"

namespace blendem::test {

inline Material table1_material() {
  Material m;
  m.name = "glass";
  return m;  // the defaults are Table 1
}

inline Model model_with(const Material& material, Vec3 lo, Vec3 hi, DampingMass mode = DampingMass::effective,
                        bool clamp = true) {
  Model model;
  model.materials.materials = {material};
  model.materials.damping_mass = mode;
  model.materials.clamp_normal = clamp;
  model.domain_min = lo;
  model.domain_max = hi;
  model.build_contact_laws();
  return model;
}

// Adds a closed box body [lo, hi] with the given wall values; rebuilds laws.
inline unsigned add_box(Model& model, Vec3 lo, Vec3 hi, double restitution, double friction) {
  const unsigned b = add_body(model, "box", box_interior(lo, hi), lo, hi);
  model.bodies[b].restitution = restitution;
  model.bodies[b].friction = friction;
  model.bodies[b].is_container = true;
  model.build_contact_laws();
  return b;
}

// Whether two particle stores hold the same ids, positions, velocities,
// spins, forces and torques, bit for bit.
inline bool same_bits(const ParticleStore& a, const ParticleStore& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  return same(a.id, b.id) && same(a.position, b.position) && same(a.velocity, b.velocity) &&
         same(a.angular_velocity, b.angular_velocity) && same(a.force, b.force) && same(a.torque, b.torque);
}

}  // namespace blendem::test
