#include "blendem/walls/body.hpp"

namespace blendem {

double RotationMotion::speed_at(double t) const {
  if (!enabled || t <= start_time) return 0;
  const double s = t - start_time;
  if (ramp_time > 0 && s < ramp_time) return speed * s / ramp_time;
  return speed;
}

double RotationMotion::angle_at(double t) const {
  if (!enabled || t <= start_time) return 0;
  const double s = t - start_time;
  if (ramp_time > 0 && s < ramp_time) return 0.5 * speed * s * s / ramp_time;
  return 0.5 * speed * ramp_time + speed * (s - ramp_time);
}

BodyPose body_pose(const Body& body, double time) {
  BodyPose pose;
  pose.axis_point = body.motion.axis_point;
  pose.axis = body.motion.axis;
  if (!body.motion.enabled) return pose;
  pose.rotation = rotation_about(body.motion.axis, body.motion.angle_at(time));
  pose.axis_point = body.motion.axis_point;
  pose.angular_velocity = body.motion.speed_at(time) * body.motion.axis;
  return pose;
}

}  // namespace blendem
