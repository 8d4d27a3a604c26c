#include "blendem/app/overlap_log.hpp"

#include <cmath>
#include <cstdio>

#include "blendem/integrate/guards.hpp"

namespace blendem {
namespace {

// The bead's gap to the surface of body b (m; negative: it overlaps it).
double gap_to_body(const Model& model, std::size_t b, Vec3 r, double radius, double time) {
  const Body& body = model.bodies[b];
  const BodyPose pose = body_pose(body, time);
  const Vec3 r_body = to_body_frame(pose, body.motion.enabled, r);
  return least_distance(model.shapes.data(), model.grids.data(), body.first_shape, body.shape_count, r_body) - radius;
}

double distance_from_axis(const RotationMotion& m, Vec3 r) {
  const Vec3 d = r - m.axis_point;
  return norm(d - dot(d, m.axis) * m.axis);
}


std::string mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", metres * 1e3);
  return buf;
}

std::string where(const Model& model, std::uint32_t id, Vec3 r, double radius, double time) {
  std::string out = "bead " + std::to_string(id);
  const char* sep = ": ";
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    out += sep + mm(gap_to_body(model, b, r, radius, time)) + " mm from '" + model.bodies[b].name + "'";
    sep = ", ";
  }
  for (const Body& b : model.bodies)
    if (b.motion.enabled) out += ", " + mm(distance_from_axis(b.motion, r)) + " mm from the axis of '" + b.name + "'";
  return out;
}

std::string at(Vec3 r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f) mm", r.x * 1e3, r.y * 1e3, r.z * 1e3);
  return buf;
}

nlohmann::json bead_json(const Model& model, std::uint32_t id, Vec3 r, double radius, double time) {
  nlohmann::json j = {{"id", id}, {"position_m", {r.x, r.y, r.z}}, {"diameter_m", 2 * radius}};
  for (std::size_t b = 0; b < model.bodies.size(); ++b)
    j["gap_to_body_m"][model.bodies[b].name] = gap_to_body(model, b, r, radius, time);
  for (const Body& b : model.bodies)
    if (b.motion.enabled) j["distance_from_axis_m"][b.name] = distance_from_axis(b.motion, r);
  return j;
}

}  // namespace

std::string describe_overlap(const Model& model, const OverlapRecord& r) {
  char head[96];
  std::snprintf(head, sizeof head, "%.1f%% of d at t = %.6g s (step %llu): ", 100 * r.fraction, r.time,
                static_cast<unsigned long long>(r.step));
  std::string out = head + ("bead " + std::to_string(r.particle_id) + " at " + at(r.position) + " with ");
  out += r.with_wall ? describe_wall_shape(model, r.partner_id)
                     : "bead " + std::to_string(r.partner_id) + " at " + at(r.partner_position);
  out += "; " + where(model, r.particle_id, r.position, r.radius, r.time);
  if (!r.with_wall) out += "; " + where(model, r.partner_id, r.partner_position, r.partner_radius, r.time);
  return out;
}

nlohmann::json overlap_json(const Model& model, const OverlapRecord& r) {
  nlohmann::json j = {{"fraction", r.fraction},
                      {"time_s", r.time},
                      {"step", r.step},
                      {"bead", bead_json(model, r.particle_id, r.position, r.radius, r.time)}};
  if (r.with_wall)
    j["wall"] = describe_wall_shape(model, r.partner_id);
  else
    j["partner"] = bead_json(model, r.partner_id, r.partner_position, r.partner_radius, r.time);
  return j;
}

}  // namespace blendem
