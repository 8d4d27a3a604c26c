#include "blendem/integrate/model.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "blendem/walls/wall_slots.hpp"

namespace blendem {

void Model::build_contact_laws() {
  materials.build_pair_laws();
  wall_law.clear();
  for (const Body& body : bodies)
    for (const Material& m : materials.materials) {
      wall_law.push_back(body.material >= 0
                             ? wall_material_law(materials, m, materials.wall_materials.at(body.material),
                                                 body.restitution, body.friction)
                             : wall_contact_law(m, body.restitution, body.friction, materials.clamp_normal,
                                                materials.contact_model, materials.rolling, materials.cohesion,
                                                materials.rolling_damping));
      wall_law.back().liggghts_tangential = materials.liggghts_tangential;
    }
}

double body_distance_at_rest(const Model& model, unsigned body, Vec3 r_world) {
  const Body& b = model.bodies[body];
  return least_distance(model.shapes.data(), model.grids.data(), b.first_shape, b.shape_count, r_world);
}

void container_box(const Model& model, Vec3& lo, Vec3& hi) {
  lo = model.domain_min, hi = model.domain_max;
  for (const Body& b : model.bodies)
    if (b.is_container) {
      lo = b.bounds_min, hi = b.bounds_max;
      return;
    }
}

unsigned add_body(Model& model, std::string name, const std::vector<Shape>& shapes, Vec3 bounds_min,
                  Vec3 bounds_max) {
  if (model.shapes.size() + shapes.size() > kMaxWallShapes)
    throw std::invalid_argument("more than " + std::to_string(kMaxWallShapes) + " wall shapes");
  Body body;
  body.name = std::move(name);
  body.first_shape = static_cast<unsigned>(model.shapes.size());
  body.shape_count = static_cast<unsigned>(shapes.size());
  body.bounds_min = bounds_min;
  body.bounds_max = bounds_max;
  model.shapes.insert(model.shapes.end(), shapes.begin(), shapes.end());
  model.bodies.push_back(body);
  return static_cast<unsigned>(model.bodies.size() - 1);
}

}  // namespace blendem
