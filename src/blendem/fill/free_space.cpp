#include "blendem/fill/free_space.hpp"

namespace blendem {

bool is_free(const Model& model, Vec3 r, double clearance) {
  for (unsigned b = 0; b < model.bodies.size(); ++b)
    if (body_distance_at_rest(model, b, r) < clearance) return false;
  return true;
}

std::vector<Vec3> free_positions(const Model& model, const std::vector<Vec3>& candidates, double clearance) {
  std::vector<Vec3> out;
  out.reserve(candidates.size());
  for (const Vec3& r : candidates)
    if (is_free(model, r, clearance)) out.push_back(r);
  return out;
}

}  // namespace blendem
