#pragma once
// Keeping only the candidate positions where a particle fits between the walls.
#include <vector>

#include "blendem/integrate/model.hpp"

namespace blendem {

// True when a sphere of radius `clearance` (m) at r touches no body at rest.
bool is_free(const Model& model, Vec3 r, double clearance);

// Removes the positions that are not free, keeping the order of the rest.
std::vector<Vec3> free_positions(const Model& model, const std::vector<Vec3>& candidates, double clearance);

}  // namespace blendem
