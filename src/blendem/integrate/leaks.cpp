#include "blendem/integrate/leaks.hpp"

#include "blendem/core/reduce.hpp"

namespace blendem {

std::size_t count_leaks(const Model& model, const State& state) {
  const ParticleStore& p = state.particles;
  // From the clock, so that a state that has not stepped yet can be checked.
  std::vector<BodyPose> poses;
  for (const Body& body : model.bodies) poses.push_back(body_pose(body, state.time));
  return deterministic_sum<std::size_t>(p.owned(), [&](std::size_t i) -> std::size_t {  // a rank's own beads
    const Vec3 r = p.position[i];
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const Body& body = model.bodies[b];
      if (body.is_container && (r.x < body.bounds_min.x || r.y < body.bounds_min.y || r.z < body.bounds_min.z ||
                                r.x > body.bounds_max.x || r.y > body.bounds_max.y || r.z > body.bounds_max.z))
        return 1;
      const BodyPose& pose = poses[b];
      const Vec3 r_body = to_body_frame(pose, body.motion.enabled, r);
      if (least_distance(model.shapes.data(), model.grids.data(), body.first_shape, body.shape_count, r_body) < 0)
        return 1;
    }
    return 0;
  });
}

}  // namespace blendem
