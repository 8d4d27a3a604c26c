// A body that is not symmetric about its axis, turned by its motion: its
// phase shows. A paddle (an analytic plane, and a box meshed and baked into a
// grid) turns about z with a ramp; a bead at rest pressed against its face at
// several moments, before, during and after the ramp, gets the turned face's
// normal, the exact overlap, and the wall's velocity ω × r at the contact point
// in its damping and tangential spring, all worked out in the test from the
// ramp's own integral. The motion's angle and speed are checked against that
// closed form, and a run of the paddle resumed from a checkpoint is bitwise
// the run straight through.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "blendem/contact/damping.hpp"
#include "blendem/geometry/mesh_shapes.hpp"
#include "blendem/geometry/sdf_bake.hpp"
#include "blendem/io/checkpoint.hpp"
#include "blendem/walls/sdf_defaults.hpp"
#include "support/scenario.hpp"

namespace blendem {
namespace {

// The ramp: from rest at t0 to speed S over T, then S.
constexpr double kS = 20, kRamp = 0.05, kStart = 0.01;  // rad/s, s, s

// ω(t) and θ(t) = ∫ω dt, written out here, not taken from the motion.
double ramp_speed(double t) {
  const double tau = t - kStart;
  if (tau <= 0) return 0;
  return tau < kRamp ? kS * tau / kRamp : kS;
}
double ramp_angle(double t) {
  const double tau = t - kStart;
  if (tau <= 0) return 0;
  if (tau < kRamp) return kS * tau * tau / (2 * kRamp);
  return kS * kRamp / 2 + kS * (tau - kRamp);
}

Vec3 turned(double theta, Vec3 v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}

// The paddle in its body frame: x from 5 to 45 mm, y ±4 mm, z ±10 mm; the
// face whose bead is tested is y = +4 mm.
constexpr double kFaceY = 0.004, kX0 = 0.025;

Model paddle_model(bool meshed) {
  const Material mat = test::table1_material();
  Model model = test::model_with(mat, {-0.06, -0.06, -0.02}, {0.06, 0.06, 0.02});
  model.gravity = {0, 0, 0};
  std::vector<Shape> shapes;
  if (meshed) {
    const double R = 0.5 * mat.diameter;
    const TriangleMesh box = box_mesh({0.005, -kFaceY, -0.01}, {0.045, kFaceY, 0.01});
    Shape s;
    s.kind = ShapeKind::grid;
    s.grid = model.add_grid(std::make_shared<const SdfGrid>(
        bake_sdf(box, {default_sdf_spacing(R), default_sdf_band(R, R), FreeSide::outside})));
    shapes.push_back(s);
  } else {
    shapes.push_back(half_space({0, kFaceY, 0}, {0, 1, 0}));
  }
  const unsigned b = add_body(model, "paddle", shapes, {-0.05, -0.05, -0.015}, {0.05, 0.05, 0.015});
  model.bodies[b].motion = {true, {0, 0, 0}, {0, 0, 1}, kS, kRamp, kStart};
  model.bodies[b].friction = 10;  // sticks: the tangential spring and dashpot act in full
  model.build_contact_laws();
  return model;
}

// A bead at rest against the face at time t, its overlap `overlap`.
State bead_on_face(const Model& model, double t, double overlap) {
  State state;
  state.step = static_cast<std::uint64_t>(std::llround(t / model.time_step));
  state.time = static_cast<double>(state.step) * model.time_step;
  const double R = 0.5 * model.materials.materials[0].diameter;
  add_particle(state.particles, model.materials, 0, turned(ramp_angle(state.time), {kX0, kFaceY + R - overlap, 0}));
  initialize(model, state);
  return state;
}

TEST(RotatingPaddle, ABeadOnTheTurnedFaceGetsItsNormalOverlapAndWallVelocity) {
  const Material mat = test::table1_material();
  const double k = mat.stiffness, R = 0.5 * mat.diameter, dt = 1e-5, overlap = 2e-5;
  const double eta = damping_factor_from_restitution(0.9) * std::sqrt(mat.mass() * k);
  for (const bool meshed : {false, true}) {
    const Model model = paddle_model(meshed);
    // Relative tolerance: the analytic plane to round-off; the baked box to
    // its float nodes (the distance field is linear near the face, which the
    // trilinear interpolant holds exactly but for the nodes' rounding).
    const double tol = meshed ? 2e-4 : 1e-9;
    // Before the start, in the ramp, at its end, after it, and past half a turn.
    for (const double t : {0.005, 0.03, 0.06, 0.1, 0.2}) {
      const State state = bead_on_face(model, t, overlap);
      const double theta = ramp_angle(t), s = ramp_speed(t);
      // In the paddle's frame: the contact point c = (x0, face, 0), the wall
      // there moves at s·ẑ × c = s·(−face, x0, 0); the bead at rest sees it
      // come at it: v_n = −s·x0 (approaching), v_t = (s·face, 0, 0).
      const double fn = k * overlap + eta * s * kX0;
      const double ft = -(k * dt + eta) * s * kFaceY;  // first step of the spring: δ_T = v_T·Δt
      const Vec3 force = turned(theta, {ft, fn, 0});
      const Vec3 torque{0, 0, R * ft};  // (−R·n) × F_T
      const double load_torque = kX0 * fn - kFaceY * ft, power = -kFaceY * s * ft + kX0 * s * fn;
      const std::string where = std::string(meshed ? "meshed" : "analytic") + " at t = " + std::to_string(t);
      const double scale = std::max(std::fabs(fn), std::fabs(ft));
      ASSERT_EQ(state.diagnostics.wall_contacts, 1u) << where;
      EXPECT_NEAR(state.particles.force[0].x, force.x, tol * scale) << where;
      EXPECT_NEAR(state.particles.force[0].y, force.y, tol * scale) << where;
      EXPECT_NEAR(state.particles.force[0].z, 0.0, tol * scale) << where;
      EXPECT_NEAR(state.particles.torque[0].z, torque.z, tol * R * scale + 1e-18) << where;
      EXPECT_NEAR(state.diagnostics.max_overlap_fraction, overlap / (2 * R), tol) << where;
      EXPECT_NEAR(state.loads[0].torque, load_torque, tol * kX0 * scale) << where;  // by the paddle on the bead, about z
      EXPECT_NEAR(state.loads[0].power, power, tol * kX0 * s * scale + 1e-18) << where;
    }
  }
}

TEST(RotatingPaddle, TheMotionFollowsTheRampInClosedForm) {
  RotationMotion m{true, {0.01, 0.02, 0}, {0, 0, 1}, kS, kRamp, kStart};
  Body body;
  body.motion = m;
  for (const double t : {0.0, 0.005, 0.01, 0.02, 0.035, 0.0599, 0.06, 0.061, 0.1, 0.5, 20.0}) {
    EXPECT_NEAR(m.speed_at(t), ramp_speed(t), 1e-12) << "t = " << t;
    EXPECT_NEAR(m.angle_at(t), ramp_angle(t), 1e-12 * (1 + ramp_angle(t))) << "t = " << t;
    // The angle is the integral of the speed (Simpson's rule on the motion's own speed).
    const int n = 20000;
    double integral = 0;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      integral += w * m.speed_at(t * i / n);
    }
    integral *= t / n / 3;
    EXPECT_NEAR(m.angle_at(t), integral, 1e-6 * (1 + integral)) << "t = " << t;
    // The pose turns a point about the axis by that angle, at that speed.
    const BodyPose pose = body_pose(body, t);
    const Vec3 about = pose.rotation * Vec3{1, 0, 0};
    EXPECT_NEAR(about.x, std::cos(ramp_angle(t)), 1e-12) << "t = " << t;
    EXPECT_NEAR(about.y, std::sin(ramp_angle(t)), 1e-12) << "t = " << t;
    EXPECT_NEAR(pose.angular_velocity.z, ramp_speed(t), 1e-12) << "t = " << t;
    const Vec3 r{0.03, 0.02, 0.004};
    const Vec3 back = to_body_frame(pose, true, pose.rotation * (r - m.axis_point) + m.axis_point);
    EXPECT_NEAR(norm(back - r), 0.0, 1e-15) << "t = " << t;
  }
  // The step's own poses: after 7000 steps of 10 µs, the angle at 70 ms.
  Model model = paddle_model(false);
  State state;
  add_particle(state.particles, model.materials, 0, {0, 0.03, 0});  // on the free side, away from the face
  advance(model, state, 7000);
  EXPECT_NEAR(state.time, 0.07, 1e-12);
  const Vec3 x = state.work.poses[0].rotation * Vec3{1, 0, 0};
  EXPECT_NEAR(std::atan2(x.y, x.x), ramp_angle(0.07), 1e-12);  // 0.7 rad
}

TEST(RotatingPaddle, AResumedRunIsTheStraightRunBitForBit) {
  for (const bool meshed : {false, true}) {
    const Model model = paddle_model(meshed);
    State state = bead_on_face(model, 0.03, 2e-5);
    advance(model, state, 40);  // the paddle pushes the bead along, mid-ramp
    const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                       ("blendem_paddle_" + std::to_string(::getpid()) + ".bin");
    write_checkpoint(file.string(), state, 7);
    State again;
    read_checkpoint(file.string(), 7, "", again);
    std::filesystem::remove(file);
    resume(model, again);
    advance(model, state, 300);
    advance(model, again, 300);
    EXPECT_TRUE(test::same_bits(state.particles, again.particles)) << (meshed ? "meshed" : "analytic");
    EXPECT_EQ(state.loads[0].torque, again.loads[0].torque);
    EXPECT_GT(norm(state.particles.velocity[0]), 0.01) << "the paddle should have set the bead moving";
  }
}

}  // namespace
}  // namespace blendem
