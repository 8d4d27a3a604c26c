// Beads in a rotating analytic drum are dragged round with it; the drum's
// torque times its angular speed is the power it reports.
#include <gtest/gtest.h>

#include "blendem/core/constants.hpp"
#include "blendem/fill/free_space.hpp"
#include "blendem/fill/lattice.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

struct DrumResult {
  double centre_x = 0;          // m, mean bead x
  double wall_layer_speed = 0;  // m/s, mean tangential speed of the beads at the wall
  double wall_speed = 0;        // m/s, of the drum surface
  double torque = 0, power = 0, speed = 0;
};

DrumResult run_drum(double rpm) {
  Material mat = test::table1_material();
  const double radius = 0.02, length = 0.012;
  const Vec3 lo{-radius, -radius, 0}, hi{radius, radius, length};
  Model model = test::model_with(mat, lo, hi);
  const unsigned drum = add_body(model, "drum",
                                 {cylinder_interior({0, 0, 0}, {0, 0, 1}, radius),
                                  half_space({0, 0, 0}, {0, 0, 1}), half_space({0, 0, length}, {0, 0, -1})},
                                 lo, hi);
  RotationMotion& motion = model.bodies[drum].motion;
  motion.enabled = true;
  motion.axis = {0, 0, 1};
  motion.speed = rpm * 2 * kPi / 60;
  motion.ramp_time = 0.05;
  model.build_contact_laws();
  State state;
  LatticeSpec lattice{{-0.012, -0.017, 0.001}, {0.012, -0.004, 0.011}, 1.6e-3, 0.05e-3, 0, 5};
  add_particles(state.particles, model.materials, 0,
                free_positions(model, lattice_positions(lattice), 0.5 * mat.diameter + 0.1e-3));
  initialize(model, state);
  while (state.time < 0.4) step(model, state);
  DrumResult r;
  const ParticleStore& p = state.particles;
  int at_wall = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    r.centre_x += p.position[i].x / p.size();
    const Vec3 radial{p.position[i].x, p.position[i].y, 0};
    // Beads touching the wall under the bed, where the normal load holds them.
    if (norm(radial) < radius - 0.6 * mat.diameter || p.position[i].y > -0.5 * radius) continue;
    // Velocity along the direction of rotation, ẑ × r̂.
    r.wall_layer_speed += dot(cross(Vec3{0, 0, 1}, (1.0 / norm(radial)) * radial), p.velocity[i]);
    ++at_wall;
  }
  r.wall_layer_speed /= at_wall;
  r.wall_speed = motion.speed * radius;
  r.torque = state.loads[drum].torque;
  r.power = state.loads[drum].power;
  r.speed = state.work.poses[drum].angular_velocity.z;
  return r;
}

TEST(Drum, BedTurnsWithTheDrumAndPowerIsTorqueTimesSpeed) {
  for (double rpm : {40.0, -40.0}) {
    const DrumResult r = run_drum(rpm);
    const double sign = rpm > 0 ? 1 : -1;
    // Counter-clockwise seen from +z, the bottom of the drum moves towards +x
    // and carries the bed up that side.
    EXPECT_GT(sign * r.centre_x, 1e-3) << rpm;
    // The layer at the wall is carried along. Free spheres roll on the wall
    // like ball bearings (no rolling resistance), so their centres move at a
    // good fraction of the wall speed rather than at all of it.
    EXPECT_GT(r.wall_layer_speed / r.wall_speed, 0.4) << rpm;
    EXPECT_LT(r.wall_layer_speed / r.wall_speed, 1.05) << rpm;
    EXPECT_GT(sign * r.torque, 0) << rpm;
    EXPECT_GT(r.power, 0) << rpm;  // the drum does work on the bed either way
    EXPECT_NEAR(r.power, r.torque * r.speed, 1e-9 * std::fabs(r.power)) << rpm;
  }
}

}  // namespace
}  // namespace blendem
