// The velocity of a rotating wall at the contact point enters the contact: a
// bead at rest on the floor of a turning drum is pulled along the wall.
#include <gtest/gtest.h>

#include "blendem/contact/damping.hpp"
#include "blendem/core/constants.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

TEST(MovingWall, WallVelocityAtContactEntersTangentialForce) {
  Material mat = test::table1_material();
  const double drum_radius = 0.05, omega = 2.0;  // rad/s
  Model model = test::model_with(mat, {-0.06, -0.06, -0.01}, {0.06, 0.06, 0.01});
  model.gravity = {0, 0, 0};
  const unsigned drum = add_body(model, "drum", {cylinder_interior({0, 0, 0}, {0, 0, 1}, drum_radius)},
                                 {-0.05, -0.05, -0.01}, {0.05, 0.05, 0.01});
  model.bodies[drum].motion = {true, {0, 0, 0}, {0, 0, 1}, omega, 0, -1};  // already turning at t = 0
  model.bodies[drum].friction = 10;  // no sliding: the spring and dashpot act
  model.build_contact_laws();
  const double R = 0.5 * mat.diameter, overlap = 1e-5;
  State state;
  add_particle(state.particles, model.materials, 0, {0, -(drum_radius - R + overlap), 0});
  initialize(model, state);
  // Contact point on the wall at radius drum_radius − overlap/2·…: r − φ·n.
  const double phi = R - overlap;
  const double contact_radius = drum_radius - R + overlap + phi;
  const double wall_speed = omega * contact_radius;  // towards +x at the bottom
  const double m = mat.mass();
  const double eta = damping_factor_from_restitution(0.9) * std::sqrt(m * mat.stiffness);
  // First evaluation: δ_T = v_T·Δt with v_T = −wall_speed·x̂, F_T = −k·δ_T − η·v_T.
  const double expected = (mat.stiffness * model.time_step + eta) * wall_speed;
  EXPECT_NEAR(state.particles.force[0].x, expected, 1e-9 * expected);
  EXPECT_NEAR(state.particles.force[0].y, mat.stiffness * overlap, 1e-9);
  // The torque spins the bead so that its bottom moves with the wall.
  EXPECT_NEAR(state.particles.torque[0].z, R * expected, 1e-9 * R * expected);
  // The drum's torque about its axis: arm × F on the bead, about +z.
  EXPECT_NEAR(state.loads[drum].torque, contact_radius * expected, 1e-9 * contact_radius * expected);
  EXPECT_NEAR(state.loads[drum].power, wall_speed * expected, 1e-9 * wall_speed * expected);
}

}  // namespace
}  // namespace blendem
