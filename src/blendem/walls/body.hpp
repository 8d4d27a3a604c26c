#pragma once
// A wall body: one or more shapes that move together rigidly. Each shape makes
// its own contact (with its own tangential history), so a bead in the corner of
// a box feels the floor and the side wall at once. The body's φ, used to place
// particles and to find leaks, is the minimum over its shapes.
#include <string>
#include <vector>

#include "blendem/core/host_device.hpp"
#include "blendem/walls/shape.hpp"

namespace blendem {

// Rigid rotation about a fixed axis; a body without it stays at rest.
struct RotationMotion {
  bool enabled = false;
  Vec3 axis_point;              // m, world frame
  Vec3 axis{0, 0, 1};           // unit
  double speed = 0;             // rad/s, positive = right-hand rule about axis
  double ramp_time = 0;         // s, linear ramp from rest to `speed`
  double start_time = 0;        // s, when the ramp begins

  // Angular speed (rad/s) and angle (rad) at time t, both in closed form so
  // that a resumed run finds exactly the same phase.
  double speed_at(double t) const;
  double angle_at(double t) const;
};

struct Body {
  std::string name;
  unsigned first_shape = 0, shape_count = 0;  // range in Model::shapes
  RotationMotion motion;
  double restitution = 0.9;  // particle–wall
  double friction = 0.3;     // particle–wall
  // What the wall is made of (MaterialTable::wall_materials), or −1: its law
  // is the bead material's wall_* values. With a material, a NaN restitution
  // or friction is the two materials' pair value.
  int material = -1;
  Vec3 bounds_min, bounds_max;  // m, world frame at rest; for the domain and leaks
  bool is_container = false;    // particles live inside its bounds
};

// The placement of a body at one instant, precomputed once per step.
struct BodyPose {
  Mat3 rotation;     // body frame → world frame
  Vec3 axis_point;   // m
  Vec3 axis{0, 0, 1};  // unit; torques are reported about this axis
  Vec3 angular_velocity;  // rad/s, world frame
};

BodyPose body_pose(const Body& body, double time);

// A world-frame point in the body's frame at this pose (its shapes are given
// in that frame); `moving` false: a body at rest, whose frame is the world's.
BLENDEM_HD inline Vec3 to_body_frame(const BodyPose& pose, bool moving, Vec3 r_world) {
  return moving ? transpose_times(pose.rotation, r_world - pose.axis_point) + pose.axis_point : r_world;
}

}  // namespace blendem
